  // lightmodel: recover the colour c of scalar colouring. VTK's code below sets
  // diffuseColor = diffuseIntensity * (c, or the property's diffuse colour);
  // with these two names redefined it yields c itself, or a negative sentinel
  // when no scalars are shown (the compiler folds the test away).
#define diffuseIntensity 1.0
#define diffuseColorUniform vec3(-1.0)
//VTK::Color::Impl
#undef diffuseIntensity
#undef diffuseColorUniform
#ifdef LM_LINEAR
  vec3 lm_c = (diffuseColor.r < 0.0) ? vec3(1.0) : lm_srgb_to_linear(diffuseColor);
#else
  vec3 lm_c = (diffuseColor.r < 0.0) ? vec3(1.0) : diffuseColor;
#endif
  diffuseColor = diffuseIntensity * ((diffuseColor.r < 0.0) ? diffuseColorUniform : diffuseColor);
#ifdef LM_BACK_C
  // VTK sets its backface uniforms (the back's colours and opacity: an opacity left at 0 discards
  // every back fragment) only where the program reads ambientIntensityBF, and lightmodel's own
  // material does not read VTK's ambient colour: read here, to no effect (vtkProperty keeps the
  // ambient coefficient in [0, 1])
  if (ambientIntensityBF < 0.0) { opacity = 0.0; }
#endif
