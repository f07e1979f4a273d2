//! A small document model rendered both as Markdown and as one self-contained HTML page (figures inline as
//! base64 PNG), so `report.md` and `report.html` always say the same thing.
//!
//! Inline markup inside text: `` `code` ``, `**bold**` and `[text](link)`; everything else is literal (escaped in
//! HTML).

pub use resilient_text::table::Table;

/// One block of a document.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A heading of level 1–4.
    Heading(u8, String),
    /// A paragraph.
    Paragraph(String),
    /// A bulleted list.
    Bullets(Vec<String>),
    /// A table.
    Table(Table),
    /// A figure: the PNG shown (inline in HTML), its path relative to the report (Markdown links it) and a caption.
    Figure {
        /// A short description for readers who cannot see it (the figure's title).
        alt: String,
        /// The PNG's path relative to the report.
        path: String,
        /// The SVG's path relative to the report (linked beside the PNG).
        svg: String,
        /// The caption.
        caption: String,
        /// The PNG bytes, inlined in HTML.
        png: Vec<u8>,
    },
    /// Preformatted text.
    Code(String),
    /// Blocks shown folded in HTML (`<details>`) under a summary line; plain in Markdown.
    Folded(String, Vec<Block>),
}

/// A titled sequence of blocks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Document {
    /// The title (the top heading).
    pub title: String,
    /// The blocks.
    pub blocks: Vec<Block>,
}

impl Document {
    /// Appends a block.
    pub fn push(&mut self, block: Block) {
        self.blocks.push(block);
    }

    /// The document as Markdown (GitHub flavour: pipe tables).
    pub fn to_markdown(&self) -> String {
        let mut out = format!("# {}\n\n", self.title);
        for block in &self.blocks {
            markdown_block(block, &mut out);
        }
        out
    }

    /// The document as one HTML page with its figures inline.
    pub fn to_html(&self) -> String {
        let mut out = String::new();
        out.push_str("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n");
        out.push_str("<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
        out.push_str(&format!("<title>{}</title>\n", escape(&self.title)));
        out.push_str(STYLE);
        out.push_str("</head>\n<body>\n");
        out.push_str(&format!("<h1>{}</h1>\n", inline_html(&self.title)));
        for block in &self.blocks {
            html_block(block, &mut out);
        }
        out.push_str("</body>\n</html>\n");
        out
    }
}

const STYLE: &str = "<style>
body { font-family: 'DejaVu Sans', 'Helvetica Neue', Arial, sans-serif; max-width: 62rem; margin: 2rem auto;
       padding: 0 1rem; line-height: 1.45; color: #1a1a1a; }
table { border-collapse: collapse; margin: 0.8rem 0 1.2rem; font-size: 0.9rem; display: block; overflow-x: auto;
        max-width: 100%; }
th, td { border: 1px solid #bbb; padding: 0.25rem 0.55rem; text-align: left; vertical-align: top; }
th { background: #f0f0f0; }
code, pre { font-family: 'DejaVu Sans Mono', Menlo, Consolas, monospace; font-size: 0.88em; }
pre { background: #f6f6f6; padding: 0.6rem; overflow-x: auto; }
figure { margin: 1rem 0 1.6rem; overflow-x: auto; }
figure img { max-width: 40rem; width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9rem; color: #333; max-width: 40rem; }
details { margin: 0.8rem 0; }
summary { cursor: pointer; font-weight: bold; }
@media (max-width: 40rem) {
  body { margin: 1rem auto; padding: 0 0.6rem; }
  h1 { font-size: 1.45rem; }
  h2 { font-size: 1.2rem; }
  table { font-size: 0.8rem; }
  th, td { padding: 0.2rem 0.35rem; min-width: 6rem; }
  /* A figure keeps a legible width (its labels are drawn in the image) and scrolls sideways instead. */
  figure img { min-width: 36rem; }
}
</style>
";

fn markdown_block(block: &Block, out: &mut String) {
    match block {
        Block::Heading(level, text) => {
            out.push_str(&format!("{} {text}\n\n", "#".repeat((*level).clamp(1, 6) as usize)));
        }
        Block::Paragraph(text) => out.push_str(&format!("{text}\n\n")),
        Block::Bullets(items) => {
            for item in items {
                out.push_str(&format!("- {item}\n"));
            }
            out.push('\n');
        }
        Block::Table(table) => {
            out.push_str(&table.to_markdown());
            out.push('\n');
        }
        Block::Figure { alt, path, svg, caption, .. } => {
            out.push_str(&format!("![{}]({path})\n\n{caption} ([SVG]({svg}))\n\n", alt.replace(['[', ']'], "")));
        }
        Block::Code(text) => out.push_str(&format!("```text\n{text}\n```\n\n")),
        Block::Folded(summary, blocks) => {
            out.push_str(&format!("**{summary}**\n\n"));
            for block in blocks {
                markdown_block(block, out);
            }
        }
    }
}

fn html_block(block: &Block, out: &mut String) {
    match block {
        Block::Heading(level, text) => {
            let level = (*level).clamp(1, 6);
            out.push_str(&format!("<h{level} id=\"{}\">{}</h{level}>\n", slug(text), inline_html(text)));
        }
        Block::Paragraph(text) => out.push_str(&format!("<p>{}</p>\n", inline_html(text))),
        Block::Bullets(items) => {
            out.push_str("<ul>\n");
            for item in items {
                out.push_str(&format!("<li>{}</li>\n", inline_html(item)));
            }
            out.push_str("</ul>\n");
        }
        Block::Table(table) => {
            out.push_str("<table>\n<thead><tr>");
            for h in &table.header {
                out.push_str(&format!("<th>{}</th>", inline_html(h)));
            }
            out.push_str("</tr></thead>\n<tbody>\n");
            for row in &table.rows {
                out.push_str("<tr>");
                for c in row {
                    out.push_str(&format!("<td>{}</td>", inline_html(c)));
                }
                out.push_str("</tr>\n");
            }
            out.push_str("</tbody>\n</table>\n");
        }
        Block::Figure { alt, svg, caption, png, .. } => {
            out.push_str(&format!(
                "<figure><img alt=\"{}\" src=\"data:image/png;base64,{}\"><figcaption>{} (<a href=\"{}\">SVG</a>)\
                 </figcaption></figure>\n",
                escape(alt),
                base64(png),
                inline_html(caption),
                escape(svg)
            ));
        }
        Block::Code(text) => out.push_str(&format!("<pre>{}</pre>\n", escape(text))),
        Block::Folded(summary, blocks) => {
            out.push_str(&format!("<details>\n<summary>{}</summary>\n", inline_html(summary)));
            for block in blocks {
                html_block(block, out);
            }
            out.push_str("</details>\n");
        }
    }
}

/// A heading's anchor as GitHub makes it: lower case, spaces to `-`, other punctuation dropped (`## Files` →
/// `files`).
pub fn slug(text: &str) -> String {
    text.chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c.to_lowercase().next().unwrap_or(c)),
            _ => None,
        })
        .collect()
}

/// Escapes `& < > "` for HTML.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            _ => out.push(c),
        }
    }
    out
}

/// Inline markup to HTML: `` `code` ``, `**bold**`, `[text](link)`; the rest escaped.
pub fn inline_html(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while !rest.is_empty() {
        if let Some(after) = rest.strip_prefix('`')
            && let Some(end) = after.find('`')
        {
            out.push_str(&format!("<code>{}</code>", escape(&after[..end])));
            rest = &after[end + 1..];
            continue;
        }
        if let Some(after) = rest.strip_prefix("**")
            && let Some(end) = after.find("**")
        {
            out.push_str(&format!("<strong>{}</strong>", inline_html(&after[..end])));
            rest = &after[end + 2..];
            continue;
        }
        if let Some(after) = rest.strip_prefix('[')
            && let Some(close) = after.find("](")
            && let Some(end) = after[close + 2..].find(')')
        {
            let label = &after[..close];
            let link = &after[close + 2..close + 2 + end];
            out.push_str(&format!("<a href=\"{}\">{}</a>", escape(link), inline_html(label)));
            rest = &after[close + 2 + end + 1..];
            continue;
        }
        let c = rest.chars().next().expect("not empty");
        out.push_str(&escape(&c.to_string()));
        rest = &rest[c.len_utf8()..];
    }
    out
}

/// Standard base64 (RFC 4648, with padding).
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[((n >> (18 - 6 * k)) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64_of_known_strings() {
        assert_eq!(base64(b""), "");
        assert_eq!(base64(b"f"), "Zg==");
        assert_eq!(base64(b"fo"), "Zm8=");
        assert_eq!(base64(b"foo"), "Zm9v");
        assert_eq!(base64(b"foobar"), "Zm9vYmFy");
        assert_eq!(base64(&[0xff, 0xfe, 0x00, 0x01]), "//4AAQ==");
    }

    #[test]
    fn inline_markup() {
        assert_eq!(inline_html("a `x < y` b"), "a <code>x &lt; y</code> b");
        assert_eq!(inline_html("**bold** & [link](a.png)"), "<strong>bold</strong> &amp; <a href=\"a.png\">link</a>");
        assert_eq!(inline_html("unclosed `tick and *star"), "unclosed `tick and *star");
        assert_eq!(inline_html("Ω = ‖x‖₂"), "Ω = ‖x‖₂");
    }

    #[test]
    fn both_renderings_hold_the_same_content() {
        let mut table = Table::new(&["state", "paper", "ours"]);
        table.push(vec!["x₁₁".into(), "0.92".into(), "diverged at t = 2.921 s".into()]);
        let document = Document {
            title: "Report".into(),
            blocks: vec![
                Block::Heading(2, "Table I".into()),
                Block::Table(table),
                Block::Paragraph("a | b".into()),
                Block::Figure {
                    alt: "Fig. 7: states".into(),
                    path: "f.png".into(),
                    svg: "f.svg".into(),
                    caption: "**Fig. 7.** States.".into(),
                    png: b"foo".to_vec(),
                },
                Block::Folded("more".into(), vec![Block::Bullets(vec!["one".into()])]),
            ],
        };
        let md = document.to_markdown();
        assert!(md.starts_with("# Report\n"));
        assert!(
            md.contains("| state | paper | ours |\n|---|---|---|\n| x₁₁ | 0.92 | diverged at t = 2.921 s |"),
            "{md}"
        );
        assert!(md.contains("![Fig. 7: states](f.png)\n\n**Fig. 7.** States. ([SVG](f.svg))"), "{md}");
        assert!(md.contains("- one"));
        let html = document.to_html();
        assert!(html.contains("<td>diverged at t = 2.921 s</td>"));
        assert!(html.contains("<h2 id=\"table-i\">Table I</h2>"));
        assert!(html.contains("data:image/png;base64,Zm9v"));
        assert!(html.contains("<details>") && html.ends_with("</html>\n"));
    }
}
