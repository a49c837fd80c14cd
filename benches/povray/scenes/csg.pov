// Family csg: four CSG trees of spheres, boxes and capped cylinders, two to
// three levels deep, each turned and placed. Cutters carry their own
// texture, so cut faces show it in both renderers. rootray twin: csg.kdl
// (capped cylinders are clipped `quadric` cylinders, a solid to CSG).
#include "common.inc"
Cam(<0, 1.5, -9>, <0, 0.2, 0>, 55)
Light(<-5, 8, -6>, <0.1, 0.1, 0.15>)
#declare CutTex = Mat(0.3, 0.6, 0.9)

// (box ∩ sphere) minus three cylinders along x, y, z.
difference {
  intersection { box { -1, 1 } sphere { 0, 1.35 } }
  cylinder { <-1.5, 0, 0>, <1.5, 0, 0>, 0.55 texture { CutTex } }
  cylinder { <0, -1.5, 0>, <0, 1.5, 0>, 0.55 texture { CutTex } }
  cylinder { <0, 0, -1.5>, <0, 0, 1.5>, 0.55 texture { CutTex } }
  Mat(0.9, 0.3, 0.25)
  rotate x*20 rotate y*-30 translate <-2.4, 0, 0>
}
// (sphere ∪ cylinder) minus a slab and a ball.
difference {
  union { sphere { 0, 1.1 } cylinder { <0, -1.6, 0>, <0, 1.6, 0>, 0.45 } }
  box { <-1.5, -0.15, -1.5>, <1.5, 0.15, 1.5> texture { CutTex } }
  sphere { <0.6, 0.6, -0.8>, 0.55 texture { CutTex } }
  Mat(0.9, 0.75, 0.3)
  rotate x*-15 rotate y*-40 translate <2.4, 0, 0>
}
// Steinmetz solid: three cylinders intersected, minus a ball.
difference {
  intersection {
    cylinder { <-1, 0, 0>, <1, 0, 0>, 0.8 }
    cylinder { <0, -1, 0>, <0, 1, 0>, 0.8 }
    cylinder { <0, 0, -1>, <0, 0, 1>, 0.8 }
  }
  sphere { 0, 0.88 texture { CutTex } }
  Mat(0.4, 0.8, 0.4)
  rotate x*35 rotate y*-45 translate <0, 1.9, 1>
}
// A box with five balls cut out and one united.
union {
  difference {
    box { <-1.2, -0.5, -0.8>, <1.2, 0.5, 0.8> }
    sphere { <-1.2, 0.5, -0.8>, 0.6 texture { CutTex } }
    sphere { <1.2, 0.5, -0.8>, 0.6 texture { CutTex } }
    sphere { <0, 0.5, 0>, 0.45 texture { CutTex } }
    sphere { <-0.6, 0, -0.8>, 0.35 texture { CutTex } }
    sphere { <0.6, 0, -0.8>, 0.35 texture { CutTex } }
  }
  sphere { <0, -0.5, 0.8>, 0.5 }
  Mat(0.8, 0.45, 0.85)
  rotate x*25 rotate y*-10 translate <0, -1.7, -0.5>
}
