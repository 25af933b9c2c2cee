//! The thread that compares the window's frames with the f64 reference: the reference
//! of a view is computed once and kept while the view is the same, so a switch of
//! variant costs only the comparison. The latest request wins: those that came while
//! it was busy are dropped.

use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::Arc;
use std::time::{Duration, Instant};

use super::super::error::{Codes, ImageError};
use super::super::measure::Reference;
use super::Key;
use lab_scene::obj::ObjData;

pub(super) struct Request {
    pub generation: u64,
    pub key: Key,
    pub data: Arc<ObjData>,
    /// The frame with the picks, and with the lab's variants (`None` when they are).
    pub frame: Codes,
    pub lab_frame: Option<Codes>,
}

/// A frame's error and, beside it, the lab's variants' for the same view.
#[derive(Clone, Debug)]
pub struct Measured {
    pub error: ImageError,
    pub lab: Option<ImageError>,
    /// Per pixel, the largest channel difference in codes, top row first.
    pub difference: Arc<Vec<f32>>,
    pub size: [u32; 2],
}

pub(super) struct Answer {
    pub generation: u64,
    pub key: Key,
    pub result: Result<Measured, String>,
    /// How long the reference took, when it had to be computed for this answer.
    pub reference_took: Option<Duration>,
}

pub(super) struct Worker {
    requests: Sender<Request>,
    answers: Receiver<Answer>,
}

impl Worker {
    /// Starts the thread; `answered` is called after each answer (to wake the window).
    pub fn start(answered: impl Fn() + Send + 'static) -> Worker {
        let (requests, asked) = channel::<Request>();
        let (told, answers) = channel();
        std::thread::spawn(move || {
            lab_scene::threads::background_priority();
            let mut kept: Option<(Key, Reference)> = None;
            while let Ok(mut request) = asked.recv() {
                while let Ok(newer) = asked.try_recv() {
                    request = newer;
                }
                let mut reference_took = None;
                let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    if !kept
                        .as_ref()
                        .is_some_and(|(k, _)| k.same_view(&request.key))
                    {
                        kept = None;
                        let start = Instant::now();
                        let key = &request.key;
                        let reference =
                            Reference::render(&request.data, &key.settings, key.step, key.size())
                                .map_err(|e| format!("{e:#}"))?;
                        reference_took = Some(start.elapsed());
                        kept = Some((request.key.clone(), reference));
                    }
                    let (_, reference) = kept.as_ref().expect("kept just above");
                    Ok(compare(&request, reference))
                }));
                let result = match run {
                    Ok(result) => result,
                    Err(_) => {
                        kept = None;
                        Err("the reference failed for this view (an internal error)".into())
                    }
                };
                let answer = Answer {
                    generation: request.generation,
                    key: request.key,
                    result,
                    reference_took,
                };
                if told.send(answer).is_err() {
                    break;
                }
                answered();
            }
        });
        Worker { requests, answers }
    }

    pub fn ask(&self, request: Request) {
        let _ = self.requests.send(request);
    }

    /// The latest answer that came since the last call, if any.
    pub fn latest(&self) -> Option<Answer> {
        self.answers.try_iter().last()
    }
}

fn compare(request: &Request, reference: &Reference) -> Measured {
    let error = ImageError::between(&request.frame, &reference.codes, None);
    let lab = (request.lab_frame.as_ref()).map(|f| ImageError::between(f, &reference.codes, None));
    Measured {
        error,
        lab,
        difference: Arc::new(request.frame.difference(&reference.codes)),
        size: [request.frame.width, request.frame.height],
    }
}
