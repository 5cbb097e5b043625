//! Peak memory of loading a hostile `.hauv` file is a small multiple of its size: the parser
//! pulls tokens one at a time and refuses a matrix, a nesting or a chain at its limit, before
//! it has read the rest. Measured with a counting allocator (this test binary's only one).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static NOW: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(l) };
        if !p.is_null() {
            let now = NOW.fetch_add(l.size(), Ordering::SeqCst) + l.size();
            PEAK.fetch_max(now, Ordering::SeqCst);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) };
        NOW.fetch_sub(l.size(), Ordering::SeqCst);
    }
}

#[global_allocator]
static A: Counting = Counting;

/// The peak of live heap bytes while `f` runs, above what was live when it started.
fn peak_of(f: impl FnOnce()) -> usize {
    let base = NOW.load(Ordering::SeqCst);
    PEAK.store(base, Ordering::SeqCst);
    f();
    PEAK.load(Ordering::SeqCst) - base
}

const MIB: usize = 1 << 20;

#[test]
fn hostile_files_load_within_a_small_multiple_of_their_size() {
    let head = "symbol x : scalar in [1, 2]\nclaim c \"hostile\": ";
    let big = 16 * MIB - 1024;
    // one 2890 × 2890 literal, a 16 MiB nesting, a 16 MiB chain, and a valid file of lets
    let literal = {
        let row = vec!["1"; 2890].join(", ");
        let mut t = format!("{head}[");
        while t.len() < big {
            t.push_str(&row);
            t.push_str("; ");
        }
        t + "1] = x\n"
    };
    let nesting = format!("{head}{} = x\n", "(".repeat(big));
    let chain = format!("{head}x{} = x\n", " + x".repeat(big / 4));
    let lets = {
        let mut t = String::from("symbol x : scalar in [1, 2]\n");
        let mut k = 0;
        while t.len() < 4 * MIB {
            t.push_str(&format!("let a{k} = x\n"));
            k += 1;
        }
        t + "claim c \"t\": a0 = x\n"
    };
    // the paper's own transcription, file by file, for the ratio a real file has
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut real: Vec<(String, String)> = Vec::new();
    for sub in ["derivations", "proofs"] {
        for e in std::fs::read_dir(dir.join(sub)).unwrap() {
            let p = e.unwrap().path();
            real.push((
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read_to_string(&p).unwrap(),
            ));
        }
    }
    real.sort();
    let mut cases: Vec<(&str, &String, bool)> = vec![
        ("literal", &literal, true),
        ("nesting", &nesting, true),
        ("chain", &chain, true),
        ("lets", &lets, false),
    ];
    cases.extend(real.iter().map(|(n, t)| (n.as_str(), t, false)));
    for (name, text, refused) in cases {
        let mut result = None;
        let peak = peak_of(|| result = Some(hauv_verify::load_text("h.hauv", text)));
        let r = result.unwrap();
        assert_eq!(r.is_err(), refused, "{name}: {:?}", r.as_ref().err());
        drop(r);
        // refused files: the parser holds what it read up to the limit, a few kB (these
        // three reached 1.7 GB and 1 GB when the whole file was lexed first); a valid file
        // holds its syntax tree, measured at ≈ 54 × its text for one-token lets (a name, a
        // position, a node and two map entries per 13 bytes): the bound is 64 ×
        let bound = if refused { MIB } else { 64 * text.len() };
        eprintln!("{name}: {} bytes of text, peak {peak} bytes", text.len());
        assert!(
            peak <= bound,
            "{name}: peak {peak} > {bound} for {} bytes",
            text.len()
        );
    }
}
