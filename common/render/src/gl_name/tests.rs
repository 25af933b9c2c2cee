//! What dropping a name does, read back from the driver: deleted on its own current
//! context, left alone anywhere else.

use glow::HasContext;

use super::{made_current, released, GlName};
use crate::headless::{HeadlessContext, RenderTarget, TargetFormat};

/// A texture that the driver knows (`glIsTexture` is true only once it was bound).
fn bound_texture(context: &HeadlessContext) -> GlName<glow::Texture> {
    let texture = GlName::create(&context.gl).unwrap();
    // SAFETY: the texture is the context's, current on this thread.
    unsafe { context.gl.bind_texture(glow::TEXTURE_2D, Some(*texture)) };
    // SAFETY: unbinding needs no name.
    unsafe { context.gl.bind_texture(glow::TEXTURE_2D, None) };
    texture
}

fn is_texture(context: &HeadlessContext, name: glow::Texture) -> bool {
    // SAFETY: a query on the context, current on this thread.
    unsafe { context.gl.is_texture(name) }
}

#[test]
fn a_name_dropped_on_its_current_context_is_deleted() {
    let context = HeadlessContext::new().unwrap();
    let texture = bound_texture(&context);
    let name = *texture;
    assert!(is_texture(&context, name), "the texture exists");
    drop(texture);
    assert!(!is_texture(&context, name), "dropping it deleted it");

    let target = RenderTarget::new(&context.gl, 4, 4, TargetFormat::Srgb8).unwrap();
    let framebuffer = *target.framebuffer;
    // SAFETY: a query on the context, current on this thread.
    assert!(unsafe { context.gl.is_framebuffer(framebuffer) });
    drop(target);
    // SAFETY: as above.
    assert!(!unsafe { context.gl.is_framebuffer(framebuffer) });
}

#[test]
fn a_name_dropped_while_its_context_is_not_current_is_left_alone() {
    let context = HeadlessContext::new().unwrap();
    let texture = bound_texture(&context);
    let name = *texture;
    // As when its context is released or gone: the drop must not reach any context.
    released(&context.gl);
    drop(texture);
    made_current(&context.gl);
    assert!(is_texture(&context, name), "nothing was deleted");
}

#[test]
fn a_name_dropped_on_another_thread_is_left_alone() {
    let context = HeadlessContext::new().unwrap();
    let texture = bound_texture(&context);
    let name = *texture;
    std::thread::spawn(move || drop(texture)).join().unwrap();
    assert!(is_texture(&context, name), "no other thread deletes it");
}
