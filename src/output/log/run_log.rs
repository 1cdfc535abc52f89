//! The log's writer thread: the run hands each logged instant over in batches, and the
//! thread builds, encodes, compresses and writes the messages; [`RunLog`] is the run's side.

use super::*;

/// One logged instant, copied for the writer thread (recycled, so steady logging allocates
/// nothing).
#[derive(Default)]
struct Item {
    r: StepResult,
    reference: Vec<JointWrench>,
    has_reference: bool,
    motion: Vec<crate::dynamics::sim::JointState>,
    has_motion: bool,
    lagrange: Option<(f64, f64)>,
    /// With `/loads` and `/labels`.
    scene: bool,
}

/// Logged instants travel to the writer thread in batches of this many (one wake-up of the
/// writer per batch, not per instant).
const BATCH: usize = 64;

/// Batches in flight between the simulation and the writer thread: enough to ride out the
/// writer's pauses (a chunk being finished), bounded so a slow disk cannot fill the memory and
/// a killed run loses little: with the batch being filled and the one being written, at most
/// (QUEUE + 2) · BATCH = 384 logged instants (0.38 s at the default 1 kHz at most) wait
/// outside the file, besides the chunk being written (at most 0.5 s, `CHUNK_SPAN`).
const QUEUE: usize = 4;

/// A batch of logged instants; `items[..used]` are filled, the rest are spare buffers.
#[derive(Default)]
struct Batch {
    items: Vec<Item>,
    used: usize,
    /// After its items, the writer says how many messages it has handed to the file so far
    /// ([`RunLog::sync`]).
    sync: bool,
}

/// What the writer thread ends with: the first error met while logging, and the finished
/// file's message count with the thread's CPU time (or the error finishing it).
type WriterOutcome = (Option<Error>, Result<(u64, Option<Duration>)>);

/// An MCAP file being written.
///
/// The file is set up (schemas, channels, robot, description, attachment, metadata) when it is
/// created; after that each logged instant is copied into a queue and a writer thread builds,
/// encodes, compresses and writes its messages, so the simulation does not wait for zstd. The
/// file's bytes are the same as if it were written in line: one thread writes them, in order.
/// A write error stops the run at the next logged step; [`RunLog::finish`] always waits for the
/// writer and finishes the file (summary and indexes), so it stays readable.
pub struct RunLog {
    tx: Option<std::sync::mpsc::SyncSender<Batch>>,
    back: std::sync::mpsc::Receiver<Batch>,
    synced: std::sync::mpsc::Receiver<u64>,
    batch: Batch,
    handle: Option<std::thread::JoinHandle<WriterOutcome>>,
    failed: std::sync::Arc<std::sync::atomic::AtomicBool>,
    failure: std::sync::Arc<std::sync::Mutex<Option<String>>>,
    path: PathBuf,
    stride: usize,
    display_stride: usize,
    /// Warnings found while setting up the file (missing meshes, ...).
    pub warnings: Vec<String>,
}

impl RunLog {
    /// Creates the file and writes the channels, the robot, the description, the attachment and
    /// the metadata.
    /// `lagrange`: the run has the seed's Lagrange solution (channels `/analytic/lagrange`,
    /// `/error/lagrange`).
    pub fn create(setup: &LogSetup, lagrange: bool) -> Result<RunLog> {
        use std::sync::atomic::{AtomicBool, Ordering};
        use std::sync::{Arc, Mutex, mpsc};
        let mut w = LogWriter::create(setup, lagrange)?;
        let (path, stride, display_stride) = (w.path.clone(), w.stride, w.display_stride);
        let warnings = std::mem::take(&mut w.warnings);
        let (tx, rx) = mpsc::sync_channel::<Batch>(QUEUE);
        let (back_tx, back) = mpsc::channel::<Batch>();
        let (synced_tx, synced) = mpsc::channel::<u64>();
        let failed = Arc::new(AtomicBool::new(false));
        let failure = Arc::new(Mutex::new(None));
        let (f1, f2) = (failed.clone(), failure.clone());
        let handle = std::thread::Builder::new()
            .name("kinetostat-log".into())
            .spawn(move || {
                let mut first_error = None;
                for batch in rx {
                    for item in &batch.items[..batch.used] {
                        if first_error.is_some() {
                            break;
                        }
                        let reference = item.has_reference.then_some(&item.reference[..]);
                        let motion = item.has_motion.then_some(&item.motion[..]);
                        if let Err(e) = w.log(&item.r, reference, motion, item.lagrange, item.scene)
                        {
                            if let Ok(mut m) = f2.lock() {
                                *m = Some(match &e {
                                    Error::Log { message, .. } => message.clone(),
                                    other => other.to_string(),
                                });
                            }
                            f1.store(true, Ordering::Release);
                            first_error = Some(e);
                        }
                    }
                    if batch.sync {
                        let _ = synced_tx.send(w.messages);
                    }
                    // Hand the buffers back; the run may have ended, then they are dropped.
                    let _ = back_tx.send(batch);
                }
                let finished = w.finish();
                (
                    first_error,
                    finished.map(|messages| (messages, thread_cpu_time())),
                )
            })
            .map_err(|e| log_error(&path, format!("cannot start the writer thread: {e}")))?;
        Ok(RunLog {
            tx: Some(tx),
            back,
            synced,
            batch: Batch::default(),
            handle: Some(handle),
            failed,
            failure,
            path,
            stride,
            display_stride,
            warnings,
        })
    }

    /// True if step `step` is one that is logged.
    pub fn logs_step(&self, step: usize) -> bool {
        step.is_multiple_of(self.stride)
    }

    fn failure(&self) -> Error {
        let m = self
            .failure
            .lock()
            .ok()
            .and_then(|m| m.clone())
            .unwrap_or_else(|| "the log writer stopped".into());
        Error::Log {
            path: self.path.clone(),
            message: m,
        }
    }

    /// Logs the results of one instant (call it for every step; it keeps one in `stride`, and
    /// the last): `reference` is the reference wrench of every joint (then of every closure,
    /// for a run with closures), `motion` the reference
    /// motion of every joint (runs with free joints), `lagrange` the seed's (M12, F23).
    pub fn log(
        &mut self,
        r: &StepResult,
        reference: Option<&[JointWrench]>,
        motion: Option<&[crate::dynamics::sim::JointState]>,
        lagrange: Option<(f64, f64)>,
        last: bool,
    ) -> Result<()> {
        // An instant with an impact at a joint stop is always logged.
        if !self.logs_step(r.step) && !last && r.impulses.is_empty() {
            return Ok(());
        }
        if self.failed.load(std::sync::atomic::Ordering::Acquire) {
            return Err(self.failure());
        }
        if self.batch.used == self.batch.items.len() {
            self.batch.items.push(Item::default());
        }
        let it = &mut self.batch.items[self.batch.used];
        self.batch.used += 1;
        it.r.step = r.step;
        it.r.time = r.time;
        it.r.joints.clone_from(&r.joints);
        it.r.wrenches.clone_from(&r.wrenches);
        it.r.link_poses.clone_from(&r.link_poses);
        it.r.loads.clone_from(&r.loads);
        it.r.impulses.clone_from(&r.impulses);
        it.r.motors.clone_from(&r.motors);
        it.r.friction.clone_from(&r.friction);
        it.r.closures.clone_from(&r.closures);
        it.has_reference = reference.is_some();
        it.reference.clear();
        it.reference.extend_from_slice(reference.unwrap_or(&[]));
        it.has_motion = motion.is_some();
        it.motion.clear();
        it.motion.extend_from_slice(motion.unwrap_or(&[]));
        it.lagrange = lagrange;
        it.scene = last || r.step.is_multiple_of(self.display_stride);
        if self.batch.used == BATCH {
            self.send_batch()?;
        }
        Ok(())
    }

    /// Sends the filled part of the current batch to the writer.
    fn send_batch(&mut self) -> Result<()> {
        if self.batch.used == 0 {
            return Ok(());
        }
        let mut next = self.back.try_recv().unwrap_or_default();
        next.used = 0;
        next.sync = false;
        let full = std::mem::replace(&mut self.batch, next);
        match &self.tx {
            Some(tx) if tx.send(full).is_ok() => Ok(()),
            _ => Err(self.failure()),
        }
    }

    /// Waits until the writer thread has handed every instant logged so far to the file's
    /// writer (encoded, and in the chunk being written: not necessarily on disk yet), and
    /// returns the number of messages it has handed over, the file's setup included. The file
    /// stays open for more.
    pub fn sync(&mut self) -> Result<u64> {
        self.send_batch()?;
        let mut marker = self.back.try_recv().unwrap_or_default();
        marker.used = 0;
        marker.sync = true;
        let sent = self.tx.as_ref().is_some_and(|tx| tx.send(marker).is_ok());
        if !sent {
            return Err(self.failure());
        }
        let n = self.synced.recv().map_err(|_| self.failure())?;
        if self.failed.load(std::sync::atomic::Ordering::Acquire) {
            return Err(self.failure());
        }
        Ok(n)
    }

    /// Waits for the writer, finishes the file (summary, indexes) and returns the number of
    /// messages written and the writer thread's CPU time; a write error met on the way is
    /// returned instead (the file is still finished, holding everything written before it).
    pub fn finish(mut self) -> Result<(u64, Option<Duration>)> {
        let sent = self.send_batch();
        drop(self.tx.take());
        let handle = self.handle.take().expect("finish is called once");
        match handle.join() {
            Ok((None, finished)) => sent.and(finished),
            Ok((Some(e), _)) => Err(e),
            Err(_) => Err(log_error(&self.path, "the log writer thread panicked")),
        }
    }

    /// The file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

impl Drop for RunLog {
    fn drop(&mut self) {
        // Never leave the writer running (and the file unfinished) if `finish` was not called;
        // what was logged is still written.
        if self.tx.is_some() {
            let _ = self.send_batch();
        }
        drop(self.tx.take());
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

/// The CPU time the calling thread has used since it started (`None` where the platform does
/// not say).
fn thread_cpu_time() -> Option<Duration> {
    #[cfg(unix)]
    {
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `ts` is a valid, writable timespec; the call only writes it.
        let rc = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
        (rc == 0).then(|| Duration::new(ts.tv_sec as u64, ts.tv_nsec as u32))
    }
    #[cfg(not(unix))]
    {
        None
    }
}
