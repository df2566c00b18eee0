//! Headless CPU renderer (issue 5, in progress): z-buffered triangles, automatic framing,
//! Lambert shading and colour maps, written as PNG. Deterministic: the same input gives the
//! same bytes.
