 #version 120 

 #extension GL_EXT_geometry_shader4 : enable void 

 main(void) 

 { 

   float d = 0.04; 

   gl_Position = gl_PositionIn[0] + vec4(0.0, d, 0.0, 0.0);  

   gl_FrontColor = vec4(1.0, 0.0, 0.0, 1.0); 

   EmitVertex(); 

   gl_Position = gl_PositionIn[0] + vec4(d, -d, 0.0, 0.0); 

   gl_FrontColor = vec4(0.0, 1.0, 0.0, 1.0); 

   EmitVertex(); 

   gl_Position = gl_PositionIn[0] + vec4(-d, -d, 0.0, 0.0); 

   gl_FrontColor = vec4(0.0, 0.0, 1.0, 1.0); 

   EmitVertex(); 

   EndPrimitive(); 

}
