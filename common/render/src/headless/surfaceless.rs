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
        unsafe { self.egl.GetProcAddress(name.as_ptr()) as *const c_void }
    }
}

impl Drop for SurfacelessContext {
    /// Releases and destroys the context. The display stays initialised: every context
    /// of this process shares it (EGL gives one display per platform).
    fn drop(&mut self) {
        if unsafe { self.egl.GetCurrentContext() } == self.context {
            let none = egl::NO_SURFACE;
            unsafe {
                self.egl
                    .MakeCurrent(self.display, none, none, egl::NO_CONTEXT)
            };
        }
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
            Err(_) => unsafe { get_proc_address(name.as_ptr()) },
        }
    }))
}

fn create(egl: &egl::Egl) -> Result<(EGLDisplay, EGLContext)> {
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
    if unsafe { egl.Initialize(display, &mut major, &mut minor) } == egl::FALSE {
        bail!(
            "cannot initialise the surfaceless EGL display ({})",
            error(egl)
        );
    }
    if unsafe { egl.BindAPI(egl::OPENGL_API) } == egl::FALSE {
        bail!("this EGL has no desktop OpenGL ({})", error(egl));
    }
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
    if unsafe { egl.MakeCurrent(display, none, none, context) } == egl::FALSE {
        let message = error(egl);
        unsafe { egl.DestroyContext(display, context) };
        bail!("cannot make the context current without a surface ({message})");
    }
    Ok((display, context))
}

/// The `GL_VERSION` of any context the display gives, for the error when it gives no
/// 3.3 core one (an old driver, or `MESA_GL_VERSION_OVERRIDE`).
fn driver_version(egl: &egl::Egl, display: EGLDisplay, config: EGLConfig) -> Option<String> {
    const VERSION: u32 = 0x1F02; // GL_VERSION
    type GetString = unsafe extern "C" fn(u32) -> *const c_char;
    let none = [egl::NONE as EGLint];
    // SAFETY: the display and config are initialised ones; the context made is current
    // only while its version string is copied, then released and destroyed.
    unsafe {
        let context = egl.CreateContext(display, config, egl::NO_CONTEXT, none.as_ptr());
        if context == egl::NO_CONTEXT {
            return None;
        }
        let mut version = None;
        let surface = egl::NO_SURFACE;
        if egl.MakeCurrent(display, surface, surface, context) != egl::FALSE {
            let address = egl.GetProcAddress(c"glGetString".as_ptr());
            if !address.is_null() {
                let get_string: GetString = std::mem::transmute(address);
                let text = get_string(VERSION);
                if !text.is_null() {
                    version = Some(CStr::from_ptr(text).to_string_lossy().into_owned());
                }
            }
            egl.MakeCurrent(display, surface, surface, egl::NO_CONTEXT);
        }
        egl.DestroyContext(display, context);
        version
    }
}

/// EGL's last error, as its code.
fn error(egl: &egl::Egl) -> String {
    format!("EGL error {:#x}", unsafe { egl.GetError() })
}
