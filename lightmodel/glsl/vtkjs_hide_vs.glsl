//VTK::PositionVC::Impl
#if __VERSION__ ${when}
  // lightmodel: ${why}; every vertex outside the clip volume, so this actor draws nothing here
  gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
#endif
