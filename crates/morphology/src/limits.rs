//! The limits on what the readers accept, in one place: every input a user names is checked
//! against these before it is trusted, so a bad file ends in an error instead of a hang, a crash or
//! an exhausted memory.

/// Largest robot description or symmetry file read, in bytes (16 MiB).
///
/// A URDF names its meshes by path rather than holding them, so even detailed descriptions stay
/// well below a megabyte (the shipped quadrupeds are about 9 KB); a symmetry file is smaller still.
/// The limit keeps a mistaken path (a log, a data set, `/dev/zero`) from being read into memory.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// Deepest element nesting accepted in a URDF.
///
/// The URDF schema nests four levels (`robot` > `link` > `inertial` > `inertia`), and descriptions
/// with vendor extensions (`gazebo`, `transmission`) rarely pass ten. The XML parsers inside
/// `urdf-rs` recurse once per level, so a file nested tens of thousands deep overflows the stack
/// and aborts the process; the text is scanned for its depth before it reaches them.
/// URDF schema: <http://wiki.ros.org/urdf/XML>.
pub const MAX_XML_DEPTH: usize = 64;

/// Largest magnitude of any number in a URDF: lengths (m), angles (rad), masses (kg), inertias
/// (kg m^2), axes and joint limits.
///
/// Legged robots measure a metre and tens of kilograms, and ROS descriptions that mean "no
/// limit" write efforts and velocities of about 1e3 to 1e4. Bounding every value by 1e6 keeps the
/// products and sums of squares in forward kinematics and centroidal momentum far from `f64`
/// overflow (a position of 1e200 squares to infinity, and the NaN that follows hides any error).
pub const MAX_ABS_VALUE: f64 = 1e6;
