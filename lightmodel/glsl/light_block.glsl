  // ${what}
  ${head}{
${index}${fetch}
    NdotL = dot(N, L);
    if (NdotL > 0.0)
    {
${front}
    }
#ifdef LM_BOTH_SIDES
    else if (NdotL < 0.0)
    {
${back}
    }
#endif
  }
