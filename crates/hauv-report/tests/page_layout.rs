//! The three HTML pages — a mission's `report.html`, a campaign's, the checker's — share one
//! layout (`hauv_report::page`): the same document head up to the title, the base stylesheet
//! first in their style and not restated after it, and nothing fetched from elsewhere.

mod common;

use hauv_report::page::BASE_STYLE;

/// What every page's head is, up to its title.
const HEAD: &str = "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\"><meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"><title>hauv — ";

fn mission_page() -> String {
    common::run_page(&hauv_sim::doc_fixture::short_mission()).2
}

fn campaign_page() -> String {
    hauv_report::campaign::campaign_html(&hauv_campaign::summarise(&[], vec![]), &[], 1)
}

fn verify_page() -> String {
    let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    hauv_report::verify::html(&report, &prog)
}

/// The page's own style: what follows the base stylesheet in its `<style>`.
fn own_style(page: &str) -> &str {
    let start = page.find("<style>").expect("a stylesheet") + "<style>".len();
    let end = page.find("</style>").expect("closed");
    let style = &page[start..end];
    assert!(
        style.starts_with(BASE_STYLE),
        "the base stylesheet comes first: {style}"
    );
    &style[BASE_STYLE.len()..]
}

#[test]
fn the_three_pages_share_one_head_and_one_base_stylesheet() {
    for (name, page) in [
        ("mission", mission_page()),
        ("campaign", campaign_page()),
        ("verify", verify_page()),
    ] {
        assert!(
            page.starts_with(HEAD),
            "{name}: {}",
            &page[..HEAD.len().min(page.len())]
        );
        assert_eq!(page.matches("<style>").count(), 1, "{name}: one stylesheet");
        let own = own_style(&page);
        assert!(!own.is_empty(), "{name}: its own rules follow the base");
        // the base's rules are not restated: each page's own rules add, they do not copy
        for rule in BASE_STYLE.split_inclusive('}') {
            assert!(!own.contains(rule), "{name} restates the base rule {rule}");
        }
        // self-contained: no script, no stylesheet or font fetched from elsewhere
        assert!(
            !page.contains("<script") && !page.contains("<link"),
            "{name}"
        );
        assert!(page.ends_with("</body></html>"), "{name}");
    }
}
