  // light ${i}: ${kind}
  L = ${L};
  NdotL = dot(N, L);
  if (NdotL ${cmp} 0.0)
  {
${body}
  }
