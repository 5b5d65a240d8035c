  // ${count} ${kind} light(s): one mat4 each in ${array} (see lightmodel/variants.py, LAYOUT)
  for (int k = 0; k < ${count}; ++k)
  {
${fetch}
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
