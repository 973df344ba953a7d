//! The importer's side of the logger callback, shared by [`crate::import`] and the FMUs'
//! unit tests: a [`LogSink`] collects `(status, category, message)` lines, and
//! [`LogSink::callbacks`] hands the FMU the C variadic logger `fh_host_logger`
//! (`src/logger.c`, compiled by `build.rs`), which formats the message with
//! `vsnprintf` and passes the text to the sink.
//!
//! Why C: the FMI logger is variadic; stable Rust cannot define a variadic function,
//! and calling a non-variadic one through the variadic pointer type is undefined
//! behaviour (an ABI mismatch), even where it happens to work. With a real variadic
//! callee the call is well defined on every ABI, and any format is handled (this
//! project's FMUs pass the preformatted message with `%` escaped as `%%`).

use std::ffi::{CStr, c_char, c_uint, c_void};
use std::sync::Mutex;

use fmi2_slave::types::*;

/// One log line from the FMU: status, category, message.
pub type LogLine = (fmi2Status, String, String);

/// The sink's callback: environment, status, category, message.
pub type SinkFn =
    unsafe extern "C" fn(env: *mut c_void, status: c_uint, category: *const c_char, message: *const c_char);

unsafe extern "C" {
    /// The C variadic logger of `logger.c`; `env` must point to a [`LogSink`].
    fn fh_host_logger(
        env: fmi2ComponentEnvironment,
        instance: fmi2String,
        status: fmi2Status,
        category: fmi2String,
        format: fmi2String,
        ...
    );
}

/// Collects the FMU's log lines. `repr(C)`: its first field is the sink the C logger
/// calls (the C side sees the prefix `struct { fh_sink_fn sink; }`).
#[repr(C)]
pub struct LogSink {
    sink: SinkFn,
    lines: Mutex<Vec<LogLine>>,
}

unsafe extern "C" fn sink(env: *mut c_void, status: c_uint, category: *const c_char, message: *const c_char) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: the C logger passes NUL-terminated strings (the FMU's category,
            // its own formatted buffer).
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: `env` is the `LogSink` whose `callbacks()` the instance was created with,
    // and it outlives the instance (the owner frees the instance first).
    if let Some(log) = unsafe { (env as *const LogSink).as_ref() } {
        let line = (status, text(category), text(message));
        log.lines.lock().unwrap_or_else(|e| e.into_inner()).push(line);
    }
}

impl LogSink {
    /// An empty sink, boxed: its address is the callbacks' component environment.
    pub fn new() -> Box<Self> {
        Box::new(Self { sink, lines: Mutex::new(Vec::new()) })
    }

    /// The callbacks to pass to fmi2Instantiate: the C logger with this sink as its
    /// environment, no memory callbacks. `self` must outlive the instance.
    pub fn callbacks(&self) -> fmi2CallbackFunctions {
        fmi2CallbackFunctions {
            logger: Some(fh_host_logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: self as *const Self as *mut c_void,
        }
    }

    /// The environment and logger to pass to fmi3InstantiateCoSimulation: this sink and
    /// its own callback, which has the signature of FMI 3.0's non-variadic
    /// `fmi3LogMessageCallback` (FMI 3.0 §2.3.1). `self` must outlive the instance.
    pub fn fmi3_logger(&self) -> (*mut c_void, SinkFn) {
        (self as *const Self as *mut c_void, self.sink)
    }

    /// The lines so far, drained.
    pub fn take(&self) -> Vec<LogLine> {
        std::mem::take(&mut *self.lines.lock().unwrap_or_else(|e| e.into_inner()))
    }

    /// A copy of the lines so far.
    pub fn lines(&self) -> Vec<LogLine> {
        self.lines.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }

    /// The message of the last line (empty if none).
    pub fn last(&self) -> String {
        self.lines.lock().unwrap_or_else(|e| e.into_inner()).last().map(|l| l.2.clone()).unwrap_or_default()
    }
}
