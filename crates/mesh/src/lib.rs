//! `scanray-mesh`: triangle meshes from OBJ (with MTL) and PLY files.
#![forbid(unsafe_code)]
