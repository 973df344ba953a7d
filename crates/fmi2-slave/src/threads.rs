//! Threads an FMU can start in its importer's process without pinning itself there.
//!
//! `std::thread::spawn` registers a thread-local destructor on the *spawning* thread
//! (std's spawn hooks). With glibc, a thread-local destructor registered by a shared
//! library (`__cxa_thread_atexit_impl`) keeps the library mapped after `dlclose` until
//! that thread exits: on an importer's main thread, for ever, so every load of a freshly
//! extracted FMU would stay in memory. The threads of this module are started with
//! `pthread_create` directly; the code they run may register thread-local destructors
//! freely: those run as the thread ends, which [`JoinHandle::join`] waits for.
//!
//! Elsewhere than on Unix, [`spawn`] is `std::thread::Builder::spawn`.

use std::cell::RefCell;
use std::io;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

/// A thread started by [`spawn`]: [`JoinHandle::join`] waits until it has ended (its
/// thread-local destructors included). Dropped without `join`, the thread is detached.
#[derive(Debug)]
pub struct JoinHandle {
    #[cfg(unix)]
    thread: Option<libc::pthread_t>,
    #[cfg(not(unix))]
    thread: Option<std::thread::JoinHandle<()>>,
}

/// Adds 1 to `counter` when the calling thread has really ended: as its thread-local
/// destructors run, which is before it can be joined. For tests that the threads of a
/// pool end (and do not merely stop working). Called twice on one thread, only the
/// second counter counts.
pub fn count_exit(counter: Arc<AtomicUsize>) {
    EXIT_MARK.with(|m| *m.borrow_mut() = Some(ExitMark(counter)));
}

/// Counts into its counter on drop (see [`count_exit`]).
struct ExitMark(Arc<AtomicUsize>);

impl Drop for ExitMark {
    fn drop(&mut self) {
        self.0.fetch_add(1, Ordering::SeqCst);
    }
}

thread_local! {
    static EXIT_MARK: RefCell<Option<ExitMark>> = const { RefCell::new(None) };
}

/// Starts a thread called `name` (at most 15 bytes are shown by the OS) that runs `f`.
/// A panic in `f` ends the thread, never the process.
pub fn spawn(name: &str, f: impl FnOnce() + Send + 'static) -> io::Result<JoinHandle> {
    imp::spawn(name, Box::new(f))
}

impl JoinHandle {
    /// Waits until the thread has ended.
    pub fn join(mut self) {
        if let Some(t) = self.thread.take() {
            imp::join(t);
        }
    }
}

impl Drop for JoinHandle {
    fn drop(&mut self) {
        if let Some(t) = self.thread.take() {
            imp::detach(t);
        }
    }
}

#[cfg(unix)]
mod imp {
    use super::JoinHandle;
    use std::ffi::{CString, c_void};
    use std::io;
    use std::panic::{AssertUnwindSafe, catch_unwind};

    /// What the new thread receives: its name and its work.
    struct Start {
        #[cfg_attr(not(target_os = "linux"), allow(dead_code))]
        name: CString,
        work: Box<dyn FnOnce() + Send>,
    }

    extern "C" fn start(arg: *mut c_void) -> *mut c_void {
        // SAFETY: `arg` is the `Box<Start>` that `spawn` leaked for this thread alone.
        let start = unsafe { Box::from_raw(arg.cast::<Start>()) };
        #[cfg(target_os = "linux")]
        // SAFETY: this thread's own handle and a NUL-terminated name of at most 15
        // bytes (Linux refuses longer ones, which only leaves the thread unnamed).
        unsafe {
            libc::pthread_setname_np(libc::pthread_self(), start.name.as_ptr());
        }
        // Unwinding out of an `extern "C"` function aborts: stop the panic here.
        let _ = catch_unwind(AssertUnwindSafe(start.work));
        std::ptr::null_mut()
    }

    pub(super) fn spawn(name: &str, work: Box<dyn FnOnce() + Send>) -> io::Result<JoinHandle> {
        let mut short: String = name.replace('\0', " ");
        while short.len() > 15 {
            short.pop();
        }
        let name = CString::new(short).unwrap_or_default();
        let arg = Box::into_raw(Box::new(Start { name, work })).cast::<c_void>();
        let mut thread = std::mem::MaybeUninit::<libc::pthread_t>::uninit();
        // SAFETY: default attributes (null); `start` takes ownership of `arg`.
        let rc = unsafe { libc::pthread_create(thread.as_mut_ptr(), std::ptr::null(), start, arg) };
        if rc != 0 {
            // SAFETY: no thread was started, so `arg` is still ours.
            drop(unsafe { Box::from_raw(arg.cast::<Start>()) });
            return Err(io::Error::from_raw_os_error(rc));
        }
        // SAFETY: pthread_create succeeded and wrote the handle.
        Ok(JoinHandle { thread: Some(unsafe { thread.assume_init() }) })
    }

    pub(super) fn join(t: libc::pthread_t) {
        // SAFETY: a joinable thread of ours, joined once (the handle is taken).
        unsafe { libc::pthread_join(t, std::ptr::null_mut()) };
    }

    pub(super) fn detach(t: libc::pthread_t) {
        // SAFETY: a joinable thread of ours, detached once (the handle is taken).
        unsafe { libc::pthread_detach(t) };
    }
}

#[cfg(not(unix))]
mod imp {
    use super::JoinHandle;
    use std::io;

    pub(super) fn spawn(name: &str, work: Box<dyn FnOnce() + Send>) -> io::Result<JoinHandle> {
        let work = move || drop(std::panic::catch_unwind(std::panic::AssertUnwindSafe(work)));
        let t = std::thread::Builder::new().name(name.to_owned()).spawn(work)?;
        Ok(JoinHandle { thread: Some(t) })
    }

    pub(super) fn join(t: std::thread::JoinHandle<()>) {
        drop(t.join());
    }

    pub(super) fn detach(t: std::thread::JoinHandle<()>) {
        drop(t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn join_waits_for_the_thread_local_destructors_and_a_panic_stays_in_the_thread() {
        let exited = Arc::new(AtomicUsize::new(0));
        let name = Arc::new(std::sync::Mutex::new(String::new()));
        let (e, n) = (exited.clone(), name.clone());
        let t = spawn("fh-test-thread-with-a-long-name", move || {
            count_exit(e);
            if cfg!(target_os = "linux") {
                *n.lock().unwrap() = std::fs::read_to_string("/proc/thread-self/comm").unwrap();
            }
        })
        .unwrap();
        t.join();
        assert_eq!(
            exited.load(Ordering::SeqCst),
            1,
            "fmi2_slave::threads: join returned before the thread ended"
        );
        if cfg!(target_os = "linux") {
            assert_eq!(name.lock().unwrap().trim_end(), "fh-test-thread-");
        }
        spawn("fh-test-panic", || panic!("stays in its thread")).unwrap().join();
    }
}
