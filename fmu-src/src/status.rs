//! The status codes both standards return: `fmi2Status` and `fmi3Status`
//! share their values (FMI 3.0 has no Pending).

#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Status {
    OK = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}
