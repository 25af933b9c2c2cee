//! GL objects that free themselves: [`GlName`] owns one name (a texture, a buffer, a
//! program, …) and deletes it when dropped, so no caller has to remember to.
//!
//! A name is deleted only on its own context, while that context is current on the
//! dropping thread: each context says when it becomes current here ([`made_current`])
//! and when it stops ([`released`]). A name dropped at any other time is left alone —
//! its context, once destroyed, frees it — rather than deleting another context's
//! object of the same number.

use std::cell::Cell;
use std::fmt;
use std::ops::Deref;
use std::sync::Arc;

use glow::HasContext;

thread_local! {
    /// The context current on this thread, by the address of its shared functions.
    static CURRENT: Cell<*const glow::Context> = const { Cell::new(std::ptr::null()) };
}

/// Says that the context `gl` loads from is now current on this thread.
pub fn made_current(gl: &Arc<glow::Context>) {
    CURRENT.with(|current| current.set(Arc::as_ptr(gl)));
}

/// Says that the context `gl` loads from is no longer current on this thread (it is
/// released or about to be destroyed); a later drop of its names deletes nothing.
pub fn released(gl: &Arc<glow::Context>) {
    CURRENT.with(|current| {
        if current.get() == Arc::as_ptr(gl) {
            current.set(std::ptr::null());
        }
    });
}

/// Whether `gl` is the context current on this thread.
pub fn is_current(gl: &Arc<glow::Context>) -> bool {
    CURRENT.with(|current| current.get() == Arc::as_ptr(gl))
}

/// A kind of GL name that [`GlName`] can own.
pub trait GlObject: Copy {
    /// Deletes the name.
    ///
    /// # Safety
    /// `self` was made by `gl`'s context, which is current on this thread, and it is
    /// not used after.
    unsafe fn delete(self, gl: &glow::Context);
}

/// A kind of GL name made by a call without arguments (all but shaders).
pub trait Creatable: GlObject {
    /// Makes a new name.
    ///
    /// # Safety
    /// `gl`'s context is current on this thread.
    unsafe fn create(gl: &glow::Context) -> Result<Self, String>;
}

macro_rules! gl_objects {
    ($($name:ty => $delete:ident $(, $create:ident)?;)*) => {$(
        impl GlObject for $name {
            unsafe fn delete(self, gl: &glow::Context) {
                // SAFETY: the caller's contract (made by this context, current here).
                unsafe { gl.$delete(self) }
            }
        }
        $(impl Creatable for $name {
            unsafe fn create(gl: &glow::Context) -> Result<Self, String> {
                // SAFETY: the caller's contract (the context is current here).
                unsafe { gl.$create() }
            }
        })?
    )*};
}

// The concrete types: `glow::Texture` and the others name them through `HasContext`,
// which the trait system cannot tell apart.
gl_objects! {
    glow::NativeProgram => delete_program, create_program;
    glow::NativeShader => delete_shader;
    glow::NativeBuffer => delete_buffer, create_buffer;
    glow::NativeVertexArray => delete_vertex_array, create_vertex_array;
    glow::NativeTexture => delete_texture, create_texture;
    glow::NativeFramebuffer => delete_framebuffer, create_framebuffer;
    glow::NativeRenderbuffer => delete_renderbuffer, create_renderbuffer;
    glow::NativeQuery => delete_query, create_query;
}

/// One GL name, deleted when dropped (see the module). Derefs to the name, which stays
/// valid while this lives.
pub struct GlName<N: GlObject> {
    name: N,
    gl: Arc<glow::Context>,
}

impl<N: Creatable> GlName<N> {
    /// Makes a new name on `gl`'s context, which must be current on this thread.
    pub fn create(gl: &Arc<glow::Context>) -> anyhow::Result<GlName<N>> {
        debug_assert!(
            is_current(gl),
            "a GL name made on a context not current here"
        );
        // SAFETY: `gl`'s context is current on this thread (this function's contract).
        let name = unsafe { N::create(gl) }.map_err(|e| anyhow::anyhow!(e))?;
        Ok(GlName::new(gl, name))
    }
}

impl<N: GlObject> GlName<N> {
    /// Takes over `name`, which `gl`'s context made: it is deleted when this drops.
    pub fn new(gl: &Arc<glow::Context>, name: N) -> GlName<N> {
        GlName {
            name,
            gl: Arc::clone(gl),
        }
    }

    /// The context's functions that made it.
    pub fn gl(&self) -> &Arc<glow::Context> {
        &self.gl
    }
}

impl<N: GlObject> Deref for GlName<N> {
    type Target = N;

    fn deref(&self) -> &N {
        &self.name
    }
}

impl<N: GlObject> Drop for GlName<N> {
    fn drop(&mut self) {
        if is_current(&self.gl) {
            // SAFETY: the name is this context's, the context is current on this thread,
            // and nobody holds the name after its owner.
            unsafe { self.name.delete(&self.gl) };
        }
    }
}

impl<N: GlObject + fmt::Debug> fmt::Debug for GlName<N> {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.debug_tuple("GlName").field(&self.name).finish()
    }
}

#[cfg(test)]
mod tests;
