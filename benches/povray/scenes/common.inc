// Shared by every POV-Ray scene of the race. `Declare=MASK=1` on the
// command line turns a scene into its hit mask: every object white and
// unlit, background black, no light.
#version 3.7;
global_settings { assumed_gamma 1.0 }
#ifndef (MASK) #declare MASK = 0; #end

// rootray: material { color R G B; ambient 0.1; diffuse 0.9; specular 0.4; shininess 40 }
#macro Mat(R, G, B)
  #if (MASK)
    texture { pigment { rgb 1 } finish { ambient 1 diffuse 0 } }
  #else
    texture { pigment { rgb <R, G, B> } finish { ambient 0.1 diffuse 0.9 specular 0.4 roughness 1/40 } }
  #end
#end

// A point light and the background; the mask has neither.
#macro Light(P, Bg)
  #if (MASK)
    background { rgb 0 }
  #else
    background { rgb Bg }
    light_source { P color rgb 1 }
  #end
#end

// 640x480 camera; A is the horizontal field of view (rootray: fov-axis "horizontal").
#macro Cam(Loc, At, A)
  camera { perspective location Loc look_at At angle A right x * 640 / 480 }
#end
