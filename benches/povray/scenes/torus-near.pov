// Family torus-near: the camera 5.5 major radii from the tori.
// rootray twin: torus-near.kdl.
#include "common.inc"
Cam(<0, 2.2, -5>, <0, 0, 0>, 40)
#include "torus.inc"
