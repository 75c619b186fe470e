//! What `mshgnn predict` does between its flags and its output file: the windows of a log or a
//! store, laid out as the checkpoint's model reads them ([`source`]), and the rows it writes
//! ([`table`]).

pub mod source;
pub mod table;
