//! One page layout for the project's three HTML reports — a mission's `report.html`
//! ([`crate::write_run`]), a campaign's ([`crate::campaign::campaign_html`]) and the checker's
//! (`hauv verify --html`, [`crate::verify::html`]): the same document head, the same base
//! stylesheet, each page adding only the rules of its own content. Self-contained: no
//! script, no font, no network.

use maud::{DOCTYPE, Markup, PreEscaped, html};

/// The rules every page shares: type, measure, headings, tables, figures, code.
pub const BASE_STYLE: &str = "body{font-family:system-ui,sans-serif;margin:auto;padding:0 1em 1em;color:#222;line-height:1.45}h2{margin-top:1.6em}table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:2px 6px;text-align:left}figure{margin:1em 0}figcaption{color:#555}code{font-size:.9em}pre{white-space:pre-wrap;font-size:.85rem}";

/// A whole page: `<!DOCTYPE html>`, `<html lang="en">`, a head with the charset, the
/// viewport, `hauv — {title}` and [`BASE_STYLE`] followed by the page's own `style`, then
/// `body`.
///
/// # Example
/// ```
/// let p = hauv_report::page::page("a test", "h1{color:#123}", maud::html! { h1 { "x < y" } });
/// assert!(p.starts_with("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"));
/// assert!(p.contains("<title>hauv — a test</title>") && p.contains(hauv_report::page::BASE_STYLE));
/// assert!(p.ends_with("<body><h1>x &lt; y</h1></body></html>")); // maud escapes
/// ```
pub fn page(title: &str, style: &str, body: Markup) -> String {
    html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                meta name="viewport" content="width=device-width, initial-scale=1";
                title { "hauv — " (title) }
                style { (PreEscaped(BASE_STYLE)) (PreEscaped(style)) }
            }
            body { (body) }
        }
    }
    .into_string()
}
