//! The pinned pixel's values off the frame's path: the reference on a thread of its
//! own, and the GPU's float value of one pixel.

use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::Result;

use lab_check::probe::{PixelProbe, TextureCache};
use lab_render::headless::{read_rgba32f, RenderTarget, TargetFormat};
use lab_render::lab::Lab;
use lab_scene::obj::ObjData;
use lab_scene::settings::Settings;

/// What the reference thread is asked: the scene's numbers, shared, and one pixel.
pub struct Request {
    pub generation: u64,
    /// The model's data, one copy per model (it can be large), shared with the window.
    pub data: Arc<ObjData>,
    pub settings: Settings,
    /// The step's number, 1 to 9: which shader the reference computes.
    pub step: usize,
    /// Origin top-left, in a frame of `settings.size`.
    pub pixel: [u32; 2],
}

/// The reference's terms for a [`Request`], and how long they took.
pub struct Answer {
    pub generation: u64,
    pub probe: Result<PixelProbe, String>,
    pub took: Duration,
}

/// A thread that computes the reference at one pixel; the latest request wins (those
/// that came while it was busy are dropped). It keeps the textures it decoded.
pub struct ReferenceWorker {
    requests: Sender<Request>,
    answers: Receiver<Answer>,
}

impl ReferenceWorker {
    /// Starts the thread; `answered` is called after each answer (to wake the window).
    pub fn start(answered: impl Fn() + Send + 'static) -> ReferenceWorker {
        let (requests, asked) = channel::<Request>();
        let (told, answers) = channel();
        std::thread::spawn(move || {
            lab_scene::threads::background_priority();
            let mut cache = TextureCache::default();
            while let Ok(mut request) = asked.recv() {
                while let Ok(newer) = asked.try_recv() {
                    request = newer;
                }
                let start = Instant::now();
                let probe = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    reference_at(&request, &mut cache)
                }));
                let probe = match probe {
                    Ok(probe) => probe.map_err(|e| format!("{e:#}")),
                    Err(_) => {
                        cache = TextureCache::default();
                        Err("the reference failed at this pixel (an internal error)".into())
                    }
                };
                let answer = Answer {
                    generation: request.generation,
                    probe,
                    took: start.elapsed(),
                };
                if told.send(answer).is_err() {
                    break;
                }
                answered();
            }
        });
        ReferenceWorker { requests, answers }
    }

    pub fn ask(&self, request: Request) {
        let _ = self.requests.send(request);
    }

    /// The latest answer that came since the last call, if any.
    pub fn latest(&self) -> Option<Answer> {
        self.answers.try_iter().last()
    }

    /// Waits up to `limit` for the answer to `generation` (older ones are dropped).
    pub fn wait_for(&self, generation: u64, limit: Duration) -> Option<Answer> {
        let end = Instant::now() + limit;
        loop {
            let left = end.checked_duration_since(Instant::now())?;
            let answer = self.answers.recv_timeout(left).ok()?;
            if answer.generation == generation {
                return Some(answer);
            }
        }
    }
}

fn reference_at(request: &Request, cache: &mut TextureCache) -> Result<PixelProbe> {
    let Request {
        data,
        settings,
        step,
        pixel,
        ..
    } = request;
    lab_check::probe::reference_of(data, settings, *step, settings.size, *pixel, cache)
}

/// The GPU's float output at one pixel: the frame drawn into a float target of the
/// view's size, as `--probe` draws it (the same viewport, so the same rasterization),
/// with only that pixel cleared and shaded. The target is kept while the size is.
#[derive(Default)]
pub struct GpuPixel {
    target: Option<RenderTarget>,
}

impl GpuPixel {
    /// The linear output at `pixel` (origin top-left) of a frame of `size`; the default
    /// framebuffer is bound after.
    pub fn read(
        &mut self,
        gl: &Arc<glow::Context>,
        lab: &mut Lab,
        size: [u32; 2],
        pixel: [u32; 2],
    ) -> Result<[f32; 4]> {
        let [width, height] = size;
        // A target of another size is deleted as it drops here.
        drop(self.target.take_if(|t| [t.width, t.height] != size));
        let target = match self.target.take() {
            Some(target) => target,
            None => RenderTarget::new(gl, width, height, TargetFormat::Float32)?,
        };
        let target = &*self.target.insert(target);
        let (x, y) = (pixel[0], height - 1 - pixel[1]);
        target.bind(gl);
        lab.render_pixel(gl, target.viewport(), [x as i32, y as i32]);
        let value = read_rgba32f(gl, [x, y, 1, 1])[0];
        // SAFETY: binds the window's own framebuffer again, which always exists.
        unsafe { glow::HasContext::bind_framebuffer(&**gl, glow::FRAMEBUFFER, None) };
        Ok(value)
    }
}
