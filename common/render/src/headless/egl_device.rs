//! The first way to a headless context: an EGL device (`EGL_EXT_device_enumeration`),
//! which needs no display at all. Mesa offers llvmpipe as one.

use std::ffi::{c_void, CStr};

use anyhow::{anyhow, Context as _, Result};
use glow::HasContext as _;
use glutin::api::egl::{context::PossiblyCurrentContext, device::Device, display::Display};
use glutin::config::{ConfigSurfaceTypes, ConfigTemplateBuilder};
use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
use glutin::prelude::*;

use crate::gl_setup::OldGl;

pub(super) struct DeviceContext {
    context: PossiblyCurrentContext,
    display: Display,
}

impl DeviceContext {
    /// The first device that gives a GL 3.3 core context, current on this thread.
    pub(super) fn new() -> Result<DeviceContext> {
        let devices: Vec<Device> = Device::query_devices()
            .map_err(|e| anyhow!("{e}"))
            .context("EGL lists no devices (EGL_EXT_device_enumeration)")?
            .collect();
        let mut last_error = anyhow!("EGL lists no devices");
        for device in &devices {
            match Self::on_device(device) {
                Ok(context) => return Ok(context),
                Err(e) => last_error = e,
            }
        }
        Err(last_error)
    }

    fn on_device(device: &Device) -> Result<DeviceContext> {
        // SAFETY: its one precondition is on a DRM display handle, and none is passed.
        let display = unsafe { Display::with_device(device, None) }?;
        let template = ConfigTemplateBuilder::default()
            .with_surface_type(ConfigSurfaceTypes::empty())
            .build();
        // SAFETY: neither the template nor the attributes name a window, the one object
        // these two calls need to be valid.
        let config = unsafe { display.find_configs(template) }?
            .next()
            .ok_or_else(|| anyhow!("no EGL config"))?;
        let attributes = ContextAttributesBuilder::new()
            .with_context_api(ContextApi::OpenGl(Some(Version::new(3, 3))))
            .with_profile(GlProfile::Core)
            .build(None);
        // SAFETY: as above, nothing names a window.
        let context = match unsafe { display.create_context(&config, &attributes) } {
            Ok(context) => context.make_current_surfaceless()?,
            Err(error) => {
                return Err(
                    match driver_version(&display, &config).and_then(|v| OldGl::of(&v)) {
                        Some(old) => anyhow!(old),
                        None => anyhow!(error),
                    },
                )
            }
        };
        Ok(DeviceContext { context, display })
    }

    pub(super) fn get_proc_address(&self, name: &CStr) -> *const c_void {
        self.display.get_proc_address(name)
    }
}

/// The `GL_VERSION` of any context the device gives, for the error when it gives no
/// 3.3 core one (an old driver, or `MESA_GL_VERSION_OVERRIDE`).
fn driver_version(display: &Display, config: &glutin::api::egl::config::Config) -> Option<String> {
    let any = ContextAttributesBuilder::new().build(None);
    // SAFETY: as in `on_device`, nothing names a window; the context is current on this
    // thread while its version is read, and released after.
    let context = unsafe { display.create_context(config, &any) }
        .ok()?
        .make_current_surfaceless()
        .ok()?;
    // SAFETY: the loader is the current context's display's.
    let gl = unsafe { glow::Context::from_loader_function_cstr(|n| display.get_proc_address(n)) };
    // SAFETY: that context is current on this thread.
    let version = unsafe { gl.get_parameter_string(glow::VERSION) };
    let _ = context.make_not_current_in_place();
    Some(version)
}

impl Drop for DeviceContext {
    fn drop(&mut self) {
        let _ = self.context.make_not_current_in_place();
    }
}
