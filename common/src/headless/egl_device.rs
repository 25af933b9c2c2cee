//! The first way to a headless context: an EGL device (`EGL_EXT_device_enumeration`),
//! which needs no display at all. Mesa offers llvmpipe as one.

use std::ffi::{c_void, CStr};

use anyhow::{anyhow, Context as _, Result};
use glutin::api::egl::{context::PossiblyCurrentContext, device::Device, display::Display};
use glutin::config::{ConfigSurfaceTypes, ConfigTemplateBuilder};
use glutin::context::{ContextApi, ContextAttributesBuilder, GlProfile, Version};
use glutin::prelude::*;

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
        let context =
            unsafe { display.create_context(&config, &attributes) }?.make_current_surfaceless()?;
        Ok(DeviceContext { context, display })
    }

    pub(super) fn get_proc_address(&self, name: &CStr) -> *const c_void {
        self.display.get_proc_address(name)
    }
}

impl Drop for DeviceContext {
    fn drop(&mut self) {
        let _ = self.context.make_not_current_in_place();
    }
}
