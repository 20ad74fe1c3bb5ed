//! Acceleration structures: bounding volume hierarchies over shapes and triangles.
