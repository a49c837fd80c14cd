//! An Embree device with its error callback: errors are collected and turned
//! into `AccelError`s instead of being printed or ignored.

use std::ffi::{c_char, c_void, CStr};
use std::sync::Mutex;

use embree4_sys as sys;

use crate::accel::AccelError;

pub struct Device {
    raw: sys::RTCDevice,
    errors: Box<Mutex<Vec<String>>>,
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
        unsafe {
            sys::rtcSetDeviceErrorFunction(
                raw,
                Some(on_error),
                &*errors as *const _ as *mut c_void,
            );
        }
        Ok(Self { raw, errors })
    }

    pub fn raw(&self) -> sys::RTCDevice {
        self.raw
    }

    /// `rtcGetDeviceProperty(VERSION)`, e.g. 40400.
    pub fn version(&self) -> isize {
        unsafe { sys::rtcGetDeviceProperty(self.raw, sys::RTCDeviceProperty::VERSION) }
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
