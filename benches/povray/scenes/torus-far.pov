// Family torus-far: the view of torus-near from 200 major radii away (same
// direction, field of view narrowed so the tori fill the same area).
// rootray twin: torus-far.kdl.
#include "common.inc"
Cam(<0, 80.54772285320338, -183.0630064845531>, <0, 0, 0>, 1.1391308251168808)
#include "torus.inc"
