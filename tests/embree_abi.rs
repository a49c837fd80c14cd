//! Guards the Embree ABI: the structs we pass must be exactly as large as
//! what Embree 4.4 writes. `embree4-sys` 0.0.12 (4.2 headers) had an 80-byte
//! `RTCRayHit`; Embree 4.4 built with instance arrays writes `instPrimID` at
//! byte 80. Each test surrounds the struct with guard bytes and fails if
//! Embree touches them, and checks that Embree wrote the fields we expect.
#![cfg(feature = "embree")]

use embree4_sys as sys;

const GUARD: u8 = 0xA5;

#[repr(C, align(16))]
struct Guarded<T> {
    before: [u8; 64],
    value: T,
    after: [u8; 64],
}

impl<T> Guarded<T> {
    fn new(value: T) -> Self {
        Self {
            before: [GUARD; 64],
            value,
            after: [GUARD; 64],
        }
    }
    fn intact(&self) -> bool {
        self.before
            .iter()
            .chain(self.after.iter())
            .all(|&b| b == GUARD)
    }
}

struct Fixture {
    device: sys::RTCDevice,
    scene: sys::RTCScene,
}

/// One triangle, instanced once (so instID and instPrimID are written).
fn fixture() -> Fixture {
    unsafe {
        let device = sys::rtcNewDevice(std::ptr::null());
        assert!(!device.is_null());
        assert_eq!(
            sys::rtcGetDeviceProperty(device, sys::RTCDeviceProperty::VERSION),
            40400
        );
        let inner = sys::rtcNewScene(device);
        let g = sys::rtcNewGeometry(device, sys::RTCGeometryType::TRIANGLE);
        let v = sys::rtcSetNewGeometryBuffer(
            g,
            sys::RTCBufferType::VERTEX,
            0,
            sys::RTCFormat::FLOAT3,
            12,
            3,
        ) as *mut [f32; 3];
        let i = sys::rtcSetNewGeometryBuffer(
            g,
            sys::RTCBufferType::INDEX,
            0,
            sys::RTCFormat::UINT3,
            12,
            1,
        ) as *mut [u32; 3];
        *v = [-1.0, -1.0, 0.0];
        *v.add(1) = [1.0, -1.0, 0.0];
        *v.add(2) = [0.0, 1.0, 0.0];
        *i = [0, 1, 2];
        sys::rtcCommitGeometry(g);
        sys::rtcAttachGeometry(inner, g);
        sys::rtcReleaseGeometry(g);
        sys::rtcCommitScene(inner);
        let scene = sys::rtcNewScene(device);
        let inst = sys::rtcNewGeometry(device, sys::RTCGeometryType::INSTANCE);
        sys::rtcSetGeometryInstancedScene(inst, inner);
        let m: [f32; 12] = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0];
        sys::rtcSetGeometryTransform(
            inst,
            0,
            sys::RTCFormat::FLOAT3X4_COLUMN_MAJOR,
            m.as_ptr() as *const _,
        );
        sys::rtcCommitGeometry(inst);
        sys::rtcAttachGeometryByID(scene, inst, 7);
        sys::rtcReleaseGeometry(inst);
        sys::rtcCommitScene(scene);
        sys::rtcReleaseScene(inner);
        Fixture { device, scene }
    }
}

impl Drop for Fixture {
    fn drop(&mut self) {
        unsafe {
            sys::rtcReleaseScene(self.scene);
            sys::rtcReleaseDevice(self.device);
        }
    }
}

fn ray() -> sys::RTCRay {
    sys::RTCRay {
        org_x: 0.0,
        org_y: 0.0,
        org_z: -1.0,
        tnear: 0.0,
        dir_x: 0.0,
        dir_y: 0.0,
        dir_z: 1.0,
        time: 0.0,
        tfar: f32::INFINITY,
        mask: u32::MAX,
        id: 0,
        flags: 0,
    }
}

#[test]
fn struct_sizes_are_the_embree_4_4_layout() {
    assert_eq!(std::mem::size_of::<sys::RTCRay>(), 48);
    assert_eq!(std::mem::size_of::<sys::RTCHit>(), 48);
    assert_eq!(std::mem::size_of::<sys::RTCRayHit>(), 96);
    assert_eq!(std::mem::size_of::<sys::RTCRayQueryContext>(), 8);
}

#[test]
fn intersect1_writes_inside_rayhit_only() {
    let f = fixture();
    let sentinel = 0x1234_5678;
    let mut rh = Guarded::new(sys::RTCRayHit {
        ray: ray(),
        hit: sys::RTCHit {
            Ng_x: 0.0,
            Ng_y: 0.0,
            Ng_z: 0.0,
            u: 0.0,
            v: 0.0,
            primID: sentinel,
            geomID: sys::RTC_INVALID_GEOMETRY_ID,
            instID: [sentinel],
            instPrimID: [sentinel],
        },
    });
    let mut ctx = Guarded::new(sys::rtc_init_ray_query_context());
    let mut args = sys::rtc_init_intersect_arguments();
    args.context = &mut ctx.value;
    unsafe { sys::rtcIntersect1(f.scene, &mut rh.value, &mut args) };
    assert!(
        rh.intact(),
        "Embree wrote past RTCRayHit: the bindings' layout is wrong"
    );
    assert!(ctx.intact(), "Embree wrote past RTCRayQueryContext");
    let hit = rh.value.hit;
    assert_eq!(hit.geomID, 0);
    assert_eq!(hit.primID, 0);
    assert_eq!(hit.instID[0], 7);
    // Embree writes instPrimID (0 for a plain instance): proves the field is
    // where Embree puts it, not past the struct.
    assert_eq!(hit.instPrimID[0], 0);
    assert!((rh.value.ray.tfar - 1.0).abs() < 1e-6);
}

#[test]
fn occluded1_writes_inside_ray_only() {
    let f = fixture();
    let mut r = Guarded::new(ray());
    let mut ctx = Guarded::new(sys::rtc_init_ray_query_context());
    let mut args = sys::rtc_init_occluded_arguments();
    args.context = &mut ctx.value;
    unsafe { sys::rtcOccluded1(f.scene, &mut r.value, &mut args) };
    assert!(
        r.intact() && ctx.intact(),
        "Embree wrote past RTCRay or the context"
    );
    assert_eq!(r.value.tfar, f32::NEG_INFINITY);
}
