//! The `egregium` command-line tool (being written).

fn main() {}
