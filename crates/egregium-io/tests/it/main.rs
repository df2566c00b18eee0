//! Integration tests of egregium-io: one test binary, one module per format.

mod corpus;
mod obj;
mod off;
mod ply;
mod read_file;
mod realworld;
mod roundtrip;
mod stl;
