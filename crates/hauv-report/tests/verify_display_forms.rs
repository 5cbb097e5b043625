//! The HTML report in the paper's symbols (issue 26): every word the page sets in an `<mi>`
//! was chosen by a declaration (a `display` form, a model builtin's form, a function name),
//! a name that only stands for an expression shows that expression, and a malformed form is
//! refused at its place.

use hauv_report::verify::mathml::undeclared_words;
use hauv_verify::display::DisplayForm;
use hauv_verify::{Settings, builtin, load_text, run};

/// The HTML page of `prog` (50 float samples a claim: the page, not the verdicts, is tested).
fn page(prog: &hauv_verify::Program) -> String {
    let report = run(
        prog,
        &Settings {
            samples: 50,
            ..Default::default()
        },
        &[],
    );
    hauv_report::verify::html(&report, prog)
}

#[test]
fn no_word_in_the_transcriptions_report_lacks_a_declared_form() {
    let page = page(&builtin().unwrap());
    let mut words = undeclared_words(&page);
    words.sort();
    words.dedup();
    assert!(
        words.is_empty(),
        "{} identifier(s) rendered as words without a display form: {}",
        words.len(),
        words.join(" ")
    );
    // the forms are used: a few of the paper's symbols, as declared
    for name in ["Tact_printed", "MRB_printed", "Fstar", "epsd", "rhs12c"] {
        assert!(
            page.contains(&format!("data-display=\"{name}\"")),
            "{name} is not rendered in its form"
        );
    }
}

#[test]
fn a_form_renders_as_declared_and_a_name_shows_what_it_stands_for() {
    const SRC: &str = "
symbol x display \"ξ_0\" : vec3 in [-1, 1]
let Fstar display \"F^*\" = x + x
let rhs12c(d) display \"R_12^c\" = d * x
claim c \"c\": Fstar = rhs12c(2)
";
    let unit = load_text("d.hauv", SRC).unwrap();
    let page = page(&hauv_verify::Program { units: vec![unit] });
    assert!(
        undeclared_words(&page).is_empty(),
        "{:?}",
        undeclared_words(&page)
    );
    // F* as a superscript, the subscripted ξ, and both definitions one level down
    assert!(page.contains("<mrow data-display=\"Fstar\"><msup><mi>F</mi><mi>*</mi></msup></mrow>"));
    assert!(page.contains("<mrow data-display=\"x\"><msub><mi>ξ</mi><mi>0</mi></msub></mrow>"));
    assert_eq!(page.matches("<mo>≔</mo>").count(), 2, "{page}");
    // and without the forms the same page has words
    let bare = SRC
        .replace(" display \"F^*\"", "")
        .replace(" display \"R_12^c\"", "");
    let mut w = undeclared_words(&self::page(&hauv_verify::Program {
        units: vec![load_text("d.hauv", &bare).unwrap()],
    }));
    w.sort();
    w.dedup();
    assert_eq!(w, ["Fstar", "rhs12c"]);
}

#[test]
fn malformed_forms_are_refused_at_their_place() {
    for (form, col) in [("_x", 18), ("a_b_c", 18), ("a^", 18), ("", 18)] {
        let src = format!("symbol x display {form:?} : scalar in [0, 1]\n");
        let e = load_text("m.hauv", &src).unwrap_err().to_string();
        assert!(
            e.contains(&format!("m.hauv:1:{col}")) && e.contains("display form"),
            "{form}: {e}"
        );
    }
    assert!(DisplayForm::parse("ε̇").is_ok() && DisplayForm::parse(&"x".repeat(65)).is_err());
}

#[test]
fn errata_and_sections_show_each_claims_own_forms() {
    // two claims that fail as printed, each with a corrected form in its own symbols: the
    // errata list both, each with its own corrected form, and each section its own forms
    const SRC: &str = "
symbol p display \"π_1\" : scalar in [1, 2]
symbol q display \"κ_2\" : scalar in [1, 2]
claim a \"first\": p + p = p
  corrected: p + p = 2 * p
claim b \"second\": q * q = q
  corrected: q * q = pow(q, 2)
claim c \"third\": p * q = q * p
";
    let page = page(&hauv_verify::Program {
        units: vec![load_text("e.hauv", SRC).unwrap()],
    });
    let errata = &page[page.find("id=\"errata\"").unwrap()..page.find("id=\"claims\"").unwrap()];
    // the summary's counts: 1 certified, 2 refuted, 1 holding, 2 failing, 0 inconclusive
    let count = |id: &str| {
        let s = &page[page.find(&format!("id=\"count-{id}\">")).unwrap()..];
        let li = &s[s.find('>').unwrap() + 1..s.find("</li>").unwrap()];
        // the item's text without its tags, and the number it starts with
        let mut text = String::new();
        let mut in_tag = false;
        for ch in li.chars() {
            match ch {
                '<' => in_tag = true,
                '>' => in_tag = false,
                _ if !in_tag => text.push(ch),
                _ => {}
            }
        }
        let digits: String = text.chars().take_while(char::is_ascii_digit).collect();
        digits
            .parse::<usize>()
            .unwrap_or_else(|_| panic!("{id}: {li}"))
    };
    assert_eq!(
        [
            "claims",
            "certified",
            "refuted",
            "holds",
            "fails",
            "inconclusive"
        ]
        .map(count),
        [3, 1, 2, 1, 2, 0]
    );
    let items: Vec<&str> = errata.split("<li class=\"erratum\">").skip(1).collect();
    assert_eq!(items.len(), 2, "{errata}");
    let (ea, eb) = (items[0], items[1]);
    assert!(
        ea.contains("#claim-a") && ea.contains("π") && !ea.contains("κ"),
        "{ea}"
    );
    assert!(
        eb.contains("#claim-b") && eb.contains("κ") && !eb.contains("π"),
        "{eb}"
    );
    assert!(
        ea.contains("Corrected form") && eb.contains("<msup>"),
        "{eb}"
    );
    let section = |id: &str| {
        let s = &page[page.find(&format!("id=\"claim-{id}\"")).unwrap()..];
        &s[..s.find("</section>").unwrap()]
    };
    assert!(section("a").contains("π") && !section("a").contains("κ"));
    assert!(section("b").contains("κ") && !section("b").contains("π"));
}

/// Each form of a claim is headed by what it is — as printed, the reading by its name, the
/// corrected form — over its equation and in the verdict table's rows, in that order.
#[test]
fn each_form_is_headed_by_what_it_is() {
    let src = "symbol x : vec3 in [-2, 2]
claim c \"t\": x + x = 3 * x
  reading \"doubled\": x + x = 2 * x
  corrected: 2 * x = x + x
";
    let prog = hauv_verify::Program {
        units: vec![load_text("f.hauv", src).unwrap()],
    };
    let p = page(&prog);
    // the headings over the equations, then the rows of the verdict table
    for (open, close) in [("<h4>", "</h4>"), ("<td>", "</td>")] {
        let at: Vec<usize> = ["as printed", "reading “doubled”", "corrected"]
            .iter()
            .map(|f| {
                let tag = format!("{open}{f}{close}");
                p.find(&tag).unwrap_or_else(|| panic!("no {tag}"))
            })
            .collect();
        assert!(at.windows(2).all(|w| w[0] < w[1]), "{open}: {at:?}");
    }
}
