//! Mesh importers: OBJ (tobj) and glTF/GLB (gltf).
