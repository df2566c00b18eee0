//! Integration tests of egregium-io: one test binary, one module per format.

mod corpus;
mod obj;
mod off;
mod ply;
mod roundtrip;
mod stl;
