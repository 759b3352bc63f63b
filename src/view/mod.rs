//! The replay viewer: one self-contained HTML page (styles, scripts and the trace inline) that
//! replays a run's trace in the browser, with no network and no server. The page's scripts are
//! asset files beside this module: `trace.js` reads the embedded trace, `draw.js` paints the
//! facade, dirt, robots and the timeline, `viewer.js` holds the playback state, the controls and
//! `window.viewer` (the page's API for tests and measurements).

use hh_swarm::run::trace::TraceSummary;

const TEMPLATE: &str = include_str!("assets/viewer.html");
const STYLE: &str = include_str!("assets/viewer.css");
const TRACE_JS: &str = include_str!("assets/trace.js");
const DRAW_JS: &str = include_str!("assets/draw.js");
const VIEWER_JS: &str = include_str!("assets/viewer.js");

/// The page replaying `trace` (checked as `summary`).
pub fn page(trace: &str, summary: &TraceSummary) -> String {
    let h = &summary.header;
    let title = format!(
        "swarm-hh replay: {} on {}, {} robots, seed {}",
        h.domain, h.layout, h.robots, h.seed
    );
    let scripts = [TRACE_JS, DRAW_JS, VIEWER_JS].join("\n");
    TEMPLATE
        .replace("{{title}}", &escape_html(&title))
        .replace("{{style}}", STYLE)
        .replace("{{script}}", &scripts)
        // Last, so nothing in the trace is taken for a placeholder.
        .replace("{{trace}}", &embeddable(trace))
}

/// The trace as the text of a `<script>` data block: every `<` (which JSON only has inside
/// strings) becomes the JSON escape `\u003c`, so no `</script>` or `<!--` can end the block.
fn embeddable(trace: &str) -> String {
    trace.trim_end().replace('<', "\\u003c")
}

fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_string_in_the_trace_cannot_close_the_script_block() {
        let text = embeddable("{\"tag\":\"</script><!--\"}\n");
        assert_eq!(text, "{\"tag\":\"\\u003c/script>\\u003c!--\"}");
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["tag"], "</script><!--");
    }
}
