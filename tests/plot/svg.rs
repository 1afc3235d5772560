//! Reading back what an SVG document holds: its texts and its lines (no SVG parser: the
//! documents are plotters' and regular).

/// The contents of every `<text>` element, trimmed.
pub fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..];
            Some(unescape(body[..body.find("</text>")?].trim()))
        })
        .collect()
}

/// The text with XML's entities replaced by their characters.
fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// True if some `<text>` reads exactly `s`.
pub fn has_text(svg: &str, s: &str) -> bool {
    texts(svg).iter().any(|t| t == s)
}

/// Stroke colour and point count of every `<polyline>`.
pub fn polylines(svg: &str) -> Vec<(String, usize)> {
    svg.split("<polyline")
        .skip(1)
        .filter_map(|p| {
            let end = p.find("/>")?;
            let p = &p[..end];
            let attr = |name: &str| {
                let key = format!("{name}=\"");
                let i = p.find(&key)? + key.len();
                Some(p[i..i + p[i..].find('"')?].to_string())
            };
            let points = attr("points")?.split_whitespace().count();
            Some((attr("stroke")?, points))
        })
        .collect()
}

/// The number of polylines drawn in a colour (`#RRGGBB`).
pub fn count_in(svg: &str, colour: &str) -> usize {
    polylines(svg).iter().filter(|(c, _)| c == colour).count()
}

/// Tick-like labels (texts that parse as numbers).
pub fn numbers(svg: &str) -> Vec<String> {
    texts(svg)
        .into_iter()
        .filter(|t| t.parse::<f64>().is_ok())
        .collect()
}

/// The labels a person would not write: a trailing `.0`, a negative zero, a run of zeros or
/// nines of rounding noise.
pub fn unclean(label: &str) -> bool {
    label.ends_with(".0")
        || label == "-0"
        || label.starts_with("-0") && label.parse::<f64>() == Ok(0.0)
        || label.contains("00000")
        || label.contains("99999")
}

/// The `text-anchor` of the `<text>` element that reads `s` (`start`, `middle`, `end`).
pub fn anchor_of(svg: &str, s: &str) -> Option<String> {
    svg.split("<text").skip(1).find_map(|t| {
        let body = &t[t.find('>')? + 1..];
        if unescape(body[..body.find("</text>")?].trim()) != s {
            return None;
        }
        let key = "text-anchor=\"";
        let i = t.find(key)? + key.len();
        Some(t[i..i + t[i..].find('"')?].to_string())
    })
}
