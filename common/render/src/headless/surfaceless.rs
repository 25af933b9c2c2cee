//! The second way: Mesa's surfaceless EGL platform (`EGL_MESA_platform_surfaceless`),
//! for an EGL that lists no devices. glutin has no surfaceless display, so this calls
//! EGL itself through glutin's own bindings.

use std::ffi::{c_char, c_void, CStr, CString};

use anyhow::{bail, Context as _, Result};
use glutin_egl_sys::egl;
use glutin_egl_sys::egl::types::{EGLConfig, EGLContext, EGLDisplay, EGLint};

use crate::gl_setup::OldGl;

/// `EGL_PLATFORM_SURFACELESS_MESA`, which glutin's bindings leave out.
const PLATFORM_SURFACELESS_MESA: egl::types::EGLenum = 0x31DD;

pub(super) struct SurfacelessContext {
    // Boxed: a thousand bytes of function pointers.
    egl: Box<egl::Egl>,
    display: EGLDisplay,
    context: EGLContext,
    // Last: the function pointers above point into it.
    _library: libloading::Library,
}

impl SurfacelessContext {
    /// A GL 3.3 core context on the surfaceless platform, current on this thread.
    pub(super) fn new() -> Result<SurfacelessContext> {
        // SAFETY: libEGL's initialisers have no preconditions; glutin loads it the same way.
        let library = unsafe { libloading::Library::new("libEGL.so.1") }
            .context("cannot load libEGL.so.1 (apt-get install libegl1)")?;
        let egl = load(&library)?;
        let context = create(&egl)?;
        Ok(SurfacelessContext {
            egl: Box::new(egl),
            display: context.0,
            context: context.1,
            _library: library,
        })
    }

    pub(super) fn get_proc_address(&self, name: &CStr) -> *const c_void {
        // SAFETY: `name` is NUL-terminated, and the library stays loaded while `self` is.
        unsafe { self.egl.GetProcAddress(name.as_ptr()) as *const c_void }
    }
}

impl Drop for SurfacelessContext {
    /// Releases and destroys the context. The display stays initialised: every context
    /// of this process shares it (EGL gives one display per platform).
    fn drop(&mut self) {
        // SAFETY: a query of this thread's EGL state; the library is still loaded.
        if unsafe { self.egl.GetCurrentContext() } == self.context {
            let none = egl::NO_SURFACE;
            // SAFETY: the display is this context's, initialised; no context is made
            // current, so no surface is needed.
            unsafe {
                self.egl
                    .MakeCurrent(self.display, none, none, egl::NO_CONTEXT)
            };
        }
        // SAFETY: the context is this display's and is not used after.
        unsafe { self.egl.DestroyContext(self.display, self.context) };
    }
}

/// EGL's functions, from the library or (extensions) through `eglGetProcAddress`.
fn load(library: &libloading::Library) -> Result<egl::Egl> {
    type GetProcAddress = unsafe extern "C" fn(*const c_char) -> *const c_void;
    // SAFETY: the type is eglGetProcAddress's signature in the EGL specification.
    let get_proc_address: libloading::Symbol<GetProcAddress> =
        unsafe { library.get(b"eglGetProcAddress\0") }
            .context("libEGL.so.1 has no eglGetProcAddress")?;
    Ok(egl::Egl::load_with(|name| {
        let name = CString::new(name).expect("EGL names have no NUL");
        // SAFETY: read as an untyped address; the bindings give it its type.
        match unsafe { library.get::<*const c_void>(name.as_bytes_with_nul()) } {
            Ok(symbol) => *symbol,
            // SAFETY: `name` is NUL-terminated and the library is loaded.
            Err(_) => unsafe { get_proc_address(name.as_ptr()) },
        }
    }))
}

fn create(egl: &egl::Egl) -> Result<(EGLDisplay, EGLContext)> {
    let display = surfaceless_display(egl)?;
    let context = core_context(egl, display)?;
    Ok((display, context))
}

/// Mesa's surfaceless display, initialised, with desktop OpenGL bound.
fn surfaceless_display(egl: &egl::Egl) -> Result<EGLDisplay> {
    // SAFETY: a query without a display, which EGL 1.5 and EGL_EXT_client_extensions
    // allow; a null result is handled below.
    let extensions = unsafe { egl.QueryString(egl::NO_DISPLAY, egl::EXTENSIONS as EGLint) };
    let extensions = if extensions.is_null() {
        ""
    } else {
        // SAFETY: EGL returns a NUL-terminated string that lives as long as the library.
        unsafe { CStr::from_ptr(extensions) }.to_str().unwrap_or("")
    };
    if !extensions
        .split(' ')
        .any(|e| e == "EGL_MESA_platform_surfaceless")
    {
        bail!("this EGL has no EGL_MESA_platform_surfaceless (Mesa's EGL has it)");
    }
    if !egl.GetPlatformDisplayEXT.is_loaded() {
        bail!("this EGL has no eglGetPlatformDisplayEXT");
    }
    let no_attributes = [egl::NONE as EGLint];
    // SAFETY: the extension's platform with its default display and an attribute list
    // ended by NONE; the function is loaded (checked above).
    let display = unsafe {
        egl.GetPlatformDisplayEXT(
            PLATFORM_SURFACELESS_MESA,
            egl::DEFAULT_DISPLAY as *mut c_void,
            no_attributes.as_ptr(),
        )
    };
    if display == egl::NO_DISPLAY {
        bail!("no surfaceless EGL display ({})", error(egl));
    }
    let (mut major, mut minor) = (0, 0);
    // SAFETY: a display EGL gave, and two integers to write.
    if unsafe { egl.Initialize(display, &mut major, &mut minor) } == egl::FALSE {
        bail!(
            "cannot initialise the surfaceless EGL display ({})",
            error(egl)
        );
    }
    // SAFETY: a plain enum argument.
    if unsafe { egl.BindAPI(egl::OPENGL_API) } == egl::FALSE {
        bail!("this EGL has no desktop OpenGL ({})", error(egl));
    }
    Ok(display)
}

/// A 3.3 core context on `display`, current without a surface.
fn core_context(egl: &egl::Egl, display: EGLDisplay) -> Result<EGLContext> {
    // Any surface type: the context draws only into framebuffer objects.
    let config_attributes = [
        egl::RENDERABLE_TYPE,
        egl::OPENGL_BIT,
        egl::SURFACE_TYPE,
        0,
        egl::NONE,
    ]
    .map(|v| v as EGLint);
    let mut config: EGLConfig = std::ptr::null();
    let mut count = 0;
    // SAFETY: the initialised display, a NONE-ended attribute list, room for one config.
    let chosen = unsafe {
        egl.ChooseConfig(
            display,
            config_attributes.as_ptr(),
            &mut config,
            1,
            &mut count,
        )
    };
    if chosen == egl::FALSE || count < 1 {
        bail!("no surfaceless EGL config for OpenGL ({})", error(egl));
    }
    let context_attributes = [
        egl::CONTEXT_MAJOR_VERSION,
        3,
        egl::CONTEXT_MINOR_VERSION,
        3,
        egl::CONTEXT_OPENGL_PROFILE_MASK,
        egl::CONTEXT_OPENGL_CORE_PROFILE_BIT,
        egl::NONE,
    ]
    .map(|v| v as EGLint);
    // SAFETY: a config of this display and a NONE-ended attribute list.
    let context = unsafe {
        egl.CreateContext(
            display,
            config,
            egl::NO_CONTEXT,
            context_attributes.as_ptr(),
        )
    };
    if context == egl::NO_CONTEXT {
        let message = error(egl);
        if let Some(old) = driver_version(egl, display, config).and_then(|v| OldGl::of(&v)) {
            return Err(anyhow::anyhow!(old));
        }
        bail!("no OpenGL 3.3 core context ({message})");
    }
    let none = egl::NO_SURFACE;
    // SAFETY: the context just made, without surfaces (EGL_KHR_surfaceless_context,
    // which Mesa's surfaceless platform has).
    if unsafe { egl.MakeCurrent(display, none, none, context) } == egl::FALSE {
        let message = error(egl);
        // SAFETY: the context is this display's and is not used after.
        unsafe { egl.DestroyContext(display, context) };
        bail!("cannot make the context current without a surface ({message})");
    }
    Ok(context)
}

/// The `GL_VERSION` of any context the display gives, for the error when it gives no
/// 3.3 core one (an old driver, or `MESA_GL_VERSION_OVERRIDE`).
fn driver_version(egl: &egl::Egl, display: EGLDisplay, config: EGLConfig) -> Option<String> {
    const VERSION: u32 = 0x1F02; // GL_VERSION
    type GetString = unsafe extern "C" fn(u32) -> *const c_char;
    let none = [egl::NONE as EGLint];
    // SAFETY: the display and config are initialised ones; the attribute list ends with
    // NONE.
    let context = unsafe { egl.CreateContext(display, config, egl::NO_CONTEXT, none.as_ptr()) };
    if context == egl::NO_CONTEXT {
        return None;
    }
    let mut version = None;
    let surface = egl::NO_SURFACE;
    // SAFETY: the context just made, without surfaces, as in `create`.
    if unsafe { egl.MakeCurrent(display, surface, surface, context) } != egl::FALSE {
        // SAFETY: a NUL-terminated name.
        let address = unsafe { egl.GetProcAddress(c"glGetString".as_ptr()) };
        if !address.is_null() {
            // SAFETY: the address is glGetString's, whose signature `GetString` is.
            let get_string: GetString = unsafe { std::mem::transmute(address) };
            // SAFETY: a context is current on this thread while it is called.
            let text = unsafe { get_string(VERSION) };
            if !text.is_null() {
                // SAFETY: GL returns a NUL-terminated string, valid while it is copied.
                let text = unsafe { CStr::from_ptr(text) };
                version = Some(text.to_string_lossy().into_owned());
            }
        }
        // SAFETY: releases the context from this thread.
        unsafe { egl.MakeCurrent(display, surface, surface, egl::NO_CONTEXT) };
    }
    // SAFETY: the context is this display's and is not used after.
    unsafe { egl.DestroyContext(display, context) };
    version
}

/// EGL's last error, as its code.
fn error(egl: &egl::Egl) -> String {
    // SAFETY: a query of this thread's EGL state.
    format!("EGL error {:#x}", unsafe { egl.GetError() })
}
