//! Integration tests of the facade: library calls on real mesh files.

mod diagnosis;
