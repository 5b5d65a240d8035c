  // ${count} ${kind} light(s), fixed-count loop
  for (int k = 0; k < ${count}; ++k)
  {
    L = ${L};
    NdotL = dot(N, L);
    if (NdotL ${cmp} 0.0)
    {
${body}
    }
  }
