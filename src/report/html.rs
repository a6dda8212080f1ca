//! The small pieces of HTML the report is made of: escaping, numbers, tables.

use std::fmt::Write as _;

/// `text` with `&`, `<`, `>`, `"` and `'` escaped, safe in element text and attributes.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            other => out.push(other),
        }
    }
    out
}

/// A number with six significant digits, exponent form outside `1e-3 ..1e6`.
pub fn number(v: f64) -> String {
    crate::data::number::format_number(v, &crate::data::number::NumberFormat::Table { significant: 6 })
}

/// A table with a header row; `cells` are HTML already (escaped by the caller). Columns in
/// `text_columns` are left-aligned (the first always is).
pub fn table(header: &[&str], cells: &[Vec<String>], text_columns: &[usize]) -> String {
    let mut out = String::from("<table>\n<thead><tr>");
    for (i, h) in header.iter().enumerate() {
        if text_columns.contains(&i) {
            let _ = write!(out, "<th class=\"text\">{}</th>", escape(h));
        } else {
            let _ = write!(out, "<th>{}</th>", escape(h));
        }
    }
    out.push_str("</tr></thead>\n<tbody>\n");
    for row in cells {
        out.push_str("<tr>");
        for (i, c) in row.iter().enumerate() {
            if text_columns.contains(&i) {
                let _ = write!(out, "<td class=\"text\">{c}</td>");
            } else {
                let _ = write!(out, "<td>{c}</td>");
            }
        }
        out.push_str("</tr>\n");
    }
    out.push_str("</tbody>\n</table>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_covers_markup_and_quotes() {
        assert_eq!(escape("a<b>&\"c'"), "a&lt;b&gt;&amp;&quot;c&#39;");
    }

    #[test]
    fn numbers_have_six_significant_digits() {
        assert_eq!(number(906.4), "906.400");
        assert_eq!(number(0.266467), "0.266467");
        assert_eq!(number(2682.0), "2682.00");
        assert_eq!(number(2.1e11), "2.10000e11");
        assert_eq!(number(0.0), "0");
    }
}
