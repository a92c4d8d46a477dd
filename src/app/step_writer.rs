//! Ports no original routine: the saved steps' files written on a thread of their own,
//! while the next steps run.
//!
//! Purpose: a saved step costs more than a step of a small run (the 400-particle shock
//! tube: about a tenth of a millisecond to format a step file's numbers and as much again
//! to create the file, against 0.09 ms for its step), so the run hands each saved step to
//! one background thread and goes on stepping; on two cores the files cost the run little
//! more than the last one's write.
//!
//! Input: jobs, each a closure that writes one saved step (its own copy of the state)
//! through what the thread owns (a run's [`StepFiles`](crate::app::output::StepFiles)).
//! Output: the files the jobs write, in the order they
//! were submitted (one thread, one queue), and the first error of any job.
//!
//! - [`StepWriter::submit`] returns at once unless [`QUEUE`] saves are already waiting (then
//!   the run waits for the thread: memory stays bounded by that many copies of the state);
//! - [`StepWriter::flush`] waits until everything submitted is written and reports the
//!   first error (the run flushes before it writes its restart data, so the restart data
//!   never names a step whose files are not complete, and at its end);
//! - after a failed write the thread writes nothing more, and the next `submit` or `flush`
//!   returns that error; dropping the writer finishes the jobs already submitted (a run
//!   that stops at an unstable step keeps every step it saved before).

use anyhow::{anyhow, Context, Result};
use std::sync::mpsc::{channel, sync_channel, Receiver, SyncSender};
use std::thread::JoinHandle;

/// Saved steps that may wait for the thread before the run waits for it.
pub const QUEUE: usize = 4;

/// One saved step's writing, given what the thread owns.
pub type Job<T> = Box<dyn FnOnce(&mut T) -> Result<()> + Send>;

enum Message<T> {
    Job(Job<T>),
    /// Answered once every earlier job has run.
    Flush(SyncSender<()>),
}

/// The writing thread of one run directory and the queue to it.
pub struct StepWriter<T> {
    queue: Option<SyncSender<Message<T>>>,
    errors: Receiver<anyhow::Error>,
    thread: Option<JoinHandle<()>>,
}

impl<T: Send + 'static> StepWriter<T> {
    /// Start the thread that owns `files`.
    pub fn spawn(files: T) -> Result<Self> {
        let (queue, jobs) = sync_channel::<Message<T>>(QUEUE);
        let (report, errors) = channel();
        let thread = std::thread::Builder::new()
            .name("sphm-output".into())
            .spawn(move || {
                let mut files = files;
                let mut failed = false;
                for message in jobs {
                    match message {
                        Message::Job(job) if !failed => {
                            if let Err(e) = job(&mut files) {
                                failed = true;
                                let _ = report.send(e);
                            }
                        }
                        Message::Job(_) => {}
                        Message::Flush(done) => {
                            let _ = done.send(());
                        }
                    }
                }
            })
            .context("cannot start the output thread")?;
        Ok(StepWriter {
            queue: Some(queue),
            errors,
            thread: Some(thread),
        })
    }

    /// Queue `job` behind the earlier ones; an earlier job's error comes back here.
    pub fn submit(&mut self, job: Job<T>) -> Result<()> {
        self.failure()?;
        self.send(Message::Job(job))
    }

    /// Wait until every job submitted so far is done; the first error of any.
    pub fn flush(&mut self) -> Result<()> {
        let (done, wait) = sync_channel(1);
        self.send(Message::Flush(done))?;
        wait.recv().map_err(|_| ended())?;
        self.failure()
    }

    fn send(&self, message: Message<T>) -> Result<()> {
        match &self.queue {
            Some(q) => q.send(message).map_err(|_| ended()),
            None => Err(ended()),
        }
    }

    fn failure(&self) -> Result<()> {
        match self.errors.try_recv() {
            Ok(e) => Err(e),
            Err(_) => Ok(()),
        }
    }
}

/// The error of a thread that is gone (it cannot be, short of a bug: its jobs return
/// their errors).
fn ended() -> anyhow::Error {
    anyhow!("the output thread ended before the run's files were written")
}

impl<T> Drop for StepWriter<T> {
    fn drop(&mut self) {
        // Closing the queue lets the thread finish what it holds and end.
        self.queue = None;
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::{Arc, Mutex};

    type Log = Arc<Mutex<Vec<usize>>>;

    fn writer() -> (StepWriter<Log>, Log) {
        let log = Log::default();
        (StepWriter::spawn(log.clone()).unwrap(), log)
    }

    fn push(n: usize) -> Job<Log> {
        Box::new(move |log: &mut Log| {
            log.lock().unwrap().push(n);
            Ok(())
        })
    }

    #[test]
    fn jobs_run_in_order_and_flush_waits_for_them() {
        let (mut w, log) = writer();
        for n in 0..3 * QUEUE {
            w.submit(push(n)).unwrap();
        }
        w.flush().unwrap();
        assert_eq!(*log.lock().unwrap(), (0..3 * QUEUE).collect::<Vec<_>>());
    }

    #[test]
    fn a_failed_job_stops_the_writing_and_its_error_comes_back() {
        let (mut w, log) = writer();
        w.submit(push(1)).unwrap();
        w.submit(Box::new(|_: &mut Log| Err(anyhow!("disk full"))))
            .unwrap();
        w.submit(push(2)).ok();
        let e = w.flush().unwrap_err();
        assert_eq!(e.to_string(), "disk full");
        assert_eq!(
            *log.lock().unwrap(),
            [1],
            "nothing is written after the failure"
        );
    }

    #[test]
    fn dropping_the_writer_finishes_what_it_was_given() {
        let (mut w, log) = writer();
        for n in 0..QUEUE {
            w.submit(push(n)).unwrap();
        }
        drop(w);
        assert_eq!(log.lock().unwrap().len(), QUEUE);
    }
}
