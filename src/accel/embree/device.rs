//! An Embree device with its error callback: errors are collected and turned
//! into `AccelError`s instead of being printed or ignored. A memory monitor
//! keeps the bytes Embree holds.

use std::ffi::{c_char, c_void, CStr};
use std::sync::atomic::{AtomicIsize, Ordering};
use std::sync::Mutex;

use embree4_sys as sys;

use crate::accel::AccelError;

pub struct Device {
    raw: sys::RTCDevice,
    errors: Box<Mutex<Vec<String>>>,
    /// Boxed: Embree holds its address.
    allocated: Box<AtomicIsize>,
}

unsafe impl Send for Device {}
unsafe impl Sync for Device {}

unsafe extern "C" fn on_error(user: *mut c_void, code: sys::RTCError, msg: *const c_char) {
    let errors = &*(user as *const Mutex<Vec<String>>);
    let text = if msg.is_null() {
        String::new()
    } else {
        CStr::from_ptr(msg).to_string_lossy().into_owned()
    };
    if let Ok(mut e) = errors.lock() {
        e.push(format!("{code:?}: {text}"));
    }
}

/// Embree reports each allocation (positive) and release (negative); the
/// count may briefly include an allocation that then fails, which Embree
/// reports back as a release.
unsafe extern "C" fn on_memory(user: *mut c_void, bytes: isize, _post: bool) -> bool {
    let allocated = &*(user as *const AtomicIsize);
    allocated.fetch_add(bytes, Ordering::Relaxed);
    true
}

impl Device {
    pub fn new() -> Result<Self, AccelError> {
        let raw = unsafe { sys::rtcNewDevice(std::ptr::null()) };
        if raw.is_null() {
            return Err(AccelError::Embree(format!(
                "rtcNewDevice failed: {:?}",
                unsafe { sys::rtcGetDeviceError(std::ptr::null_mut()) }
            )));
        }
        let errors = Box::new(Mutex::new(Vec::new()));
        let allocated = Box::new(AtomicIsize::new(0));
        unsafe {
            sys::rtcSetDeviceErrorFunction(
                raw,
                Some(on_error),
                &*errors as *const _ as *mut c_void,
            );
            sys::rtcSetDeviceMemoryMonitorFunction(
                raw,
                Some(on_memory),
                &*allocated as *const _ as *mut c_void,
            );
        }
        Ok(Self {
            raw,
            errors,
            allocated,
        })
    }

    pub fn raw(&self) -> sys::RTCDevice {
        self.raw
    }

    /// `rtcGetDeviceProperty(VERSION)`, e.g. 40400.
    pub fn version(&self) -> isize {
        unsafe { sys::rtcGetDeviceProperty(self.raw, sys::RTCDeviceProperty::VERSION) }
    }

    /// Bytes Embree holds on this device now.
    pub fn allocated_bytes(&self) -> usize {
        self.allocated.load(Ordering::Relaxed).max(0) as usize
    }

    pub fn take_error(&self) -> Option<String> {
        let mut e = self.errors.lock().ok()?;
        (!e.is_empty()).then(|| e.drain(..).collect::<Vec<_>>().join("; "))
    }

    pub fn error_or(&self, fallback: &str) -> AccelError {
        AccelError::Embree(self.take_error().unwrap_or_else(|| fallback.to_string()))
    }
}

impl Drop for Device {
    fn drop(&mut self) {
        unsafe { sys::rtcReleaseDevice(self.raw) };
    }
}
