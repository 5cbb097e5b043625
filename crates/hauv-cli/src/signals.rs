//! SIGINT/SIGTERM: the first asks the running command to stop at its next safe point (a
//! simulation ends at the next controller sample and writes a complete, marked result); the
//! second exits at once after removing staging directories and claimed, empty outputs.

use std::sync::OnceLock;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static STOP: AtomicBool = AtomicBool::new(false);
static INSTALLED: OnceLock<()> = OnceLock::new();

/// The flag the first signal sets.
pub fn stop_flag() -> &'static AtomicBool {
    &STOP
}

/// Whether a stop was requested.
pub fn stopped() -> bool {
    STOP.load(Ordering::Relaxed)
}

/// Installs the handler (once). A failure to install is reported, not fatal.
pub fn install() {
    INSTALLED.get_or_init(|| {
        static COUNT: AtomicUsize = AtomicUsize::new(0);
        let r = ctrlc::set_handler(|| {
            if COUNT.fetch_add(1, Ordering::SeqCst) == 0 {
                STOP.store(true, Ordering::SeqCst);
                eprintln!(
                    "\nhauv: stopping at the next safe point (interrupt again to quit at once)"
                );
            } else {
                hauv_report::cleanup_on_exit();
                std::process::exit(130);
            }
        });
        if let Err(e) = r {
            eprintln!("hauv: warning: cannot handle SIGINT/SIGTERM: {e}");
        }
    });
}
