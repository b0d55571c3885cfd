//! Number formatting shared by the Markdown report and the terminal summary.

/// `x` to `digits` significant digits, in plain or scientific notation by magnitude;
/// `—` for a missing or non-finite value.
pub fn fmt_number(x: Option<f64>, digits: usize) -> String {
    match x {
        Some(0.0) => "0".into(),
        Some(x) if x.is_finite() => {
            let e = x.abs().log10().floor() as i32;
            if (-3..6).contains(&e) {
                let decimals = (digits as i32 - 1 - e).max(0) as usize;
                format!("{x:.decimals$}")
            } else {
                format!("{x:.prec$e}", prec = digits.saturating_sub(1))
            }
        }
        _ => "—".into(),
    }
}

/// A duration with a unit that keeps it readable (ns, µs, ms, s).
pub fn fmt_seconds(s: Option<f64>) -> String {
    match s {
        Some(s) if s.is_finite() && s > 0.0 => {
            let (v, unit) = if s < 1e-6 {
                (s * 1e9, "ns")
            } else if s < 1e-3 {
                (s * 1e6, "µs")
            } else if s < 1.0 {
                (s * 1e3, "ms")
            } else {
                (s, "s")
            };
            format!("{} {unit}", fmt_number(Some(v), 3))
        }
        _ => "—".into(),
    }
}

/// Text from a suite (a case name, a description, a source) made safe for Markdown: HTML
/// and Markdown specials are escaped so that they show as written (no heading, link, tag
/// or table cell is made), and control characters, which would break a line or a table,
/// are shown as `↵` (a line break) or a space.
pub fn md_text(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '\n' => out.push('↵'),
            '\\' | '`' | '*' | '_' | '[' | ']' | '{' | '}' | '(' | ')' | '#' | '+' | '!' | '|'
            | '~' | '"' => {
                out.push('\\');
                out.push(c);
            }
            c if c.is_control() => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// Text from a suite made safe for a terminal: control characters (a line break, an
/// escape sequence) are shown as `↵` or a space, so that a name cannot break the table
/// or drive the terminal.
pub fn plain_text(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            '\n' => '↵',
            c if c.is_control() => ' ',
            c => c,
        })
        .collect()
}

/// A test's resolution: the smallest relative bias it detects with the power asked for.
pub fn fmt_resolution(p: Option<&crate::gate::PowerStatement>) -> String {
    match p {
        None => "—".into(),
        Some(p) => match p.resolution {
            Some(r) if r.is_finite() => format!("{r:.2e}"),
            Some(_) => "∞".into(),
            None => "none".into(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_durations() {
        assert_eq!(fmt_number(Some(1.23456789), 4), "1.235");
        assert_eq!(fmt_number(Some(1234.4), 3), "1234");
        assert_eq!(fmt_number(Some(2.5e-7), 3), "2.50e-7");
        assert_eq!(fmt_number(None, 3), "—");
        assert_eq!(fmt_number(Some(f64::NAN), 3), "—");
        assert_eq!(fmt_seconds(Some(1.5e-6)), "1.50 µs");
        assert_eq!(fmt_seconds(Some(2.0)), "2.00 s");
    }

    #[test]
    fn suite_text_cannot_make_markdown_or_html_or_break_a_line() {
        let name = "evil\n# heading <script>alert(1)</script> | [x](y) *b*";
        let md = md_text(name);
        assert!(!md.contains('\n') && !md.contains("<script>"), "{md}");
        assert_eq!(
            md,
            "evil↵\\# heading &lt;script&gt;alert\\(1\\)&lt;/script&gt; \\| \\[x\\]\\(y\\) \\*b\\*"
        );
        assert_eq!(md_text("disk light, camera"), "disk light, camera");
        assert_eq!(plain_text("a\nb\u{1b}[31mc"), "a↵b [31mc");
    }
}
