//! [`Shared`]: the mutable state of a `#[pyclass(frozen)]` object that several Python threads
//! may use at once, one call at a time.

use std::ops::{Deref, DerefMut};
use std::sync::{Mutex, MutexGuard, PoisonError, TryLockError};
use std::thread::{self, ThreadId};

use pyo3::prelude::*;
use pyo3::sync::MutexExt;

use crate::errors;

/// A value behind a lock. A call that finds it taken by another thread waits with the
/// interpreter released (pyo3's `lock_py_attached`, so the holder can re-attach: no deadlock
/// with the GIL); a call from the thread that holds it (a Python signal handler, run between
/// the chunks of a long batch, calling back into the same object) raises `zmp.InputError`
/// instead of deadlocking. A non-frozen pyclass would raise pyo3's "Already borrowed".
/// A panic while locked (caught by `errors::guard`) does not lock the value for good.
pub struct Shared<T> {
    value: Mutex<T>,
    holder: Mutex<Option<ThreadId>>,
}

/// The value, locked; the lock is released when it is dropped.
pub struct Guard<'a, T> {
    value: MutexGuard<'a, T>,
    holder: &'a Mutex<Option<ThreadId>>,
}

impl<T> Shared<T> {
    /// `value`, unlocked.
    pub fn new(value: T) -> Self {
        Self {
            value: Mutex::new(value),
            holder: Mutex::new(None),
        }
    }

    /// The value, locked for this thread (`what` names it in the error of a re-entrant call).
    pub fn lock(&self, py: Python<'_>, what: &str) -> PyResult<Guard<'_, T>> {
        let me = thread::current().id();
        let value = match self.value.try_lock() {
            Ok(v) => v,
            Err(TryLockError::Poisoned(p)) => p.into_inner(),
            Err(TryLockError::WouldBlock) => {
                if *holder(&self.holder) == Some(me) {
                    return Err(errors::input(format!(
                        "{what} is in use by a call on this same thread (a signal handler calling it during a long call?)"
                    )));
                }
                self.value
                    .lock_py_attached(py)
                    .unwrap_or_else(PoisonError::into_inner)
            }
        };
        *holder(&self.holder) = Some(me);
        Ok(Guard {
            value,
            holder: &self.holder,
        })
    }
}

/// The holder's id, locked (held for an assignment only, never poisoned in practice).
fn holder(h: &Mutex<Option<ThreadId>>) -> MutexGuard<'_, Option<ThreadId>> {
    h.lock().unwrap_or_else(PoisonError::into_inner)
}

impl<T> Drop for Guard<'_, T> {
    fn drop(&mut self) {
        *holder(self.holder) = None;
    }
}

impl<T> Deref for Guard<'_, T> {
    type Target = T;
    fn deref(&self) -> &T {
        &self.value
    }
}

impl<T> DerefMut for Guard<'_, T> {
    fn deref_mut(&mut self) -> &mut T {
        &mut self.value
    }
}
