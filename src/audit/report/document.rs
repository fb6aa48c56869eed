//! The report as a document: a few kinds of block (heading, paragraph, list, table, figure,
//! a group with an id) holding spans (text, strong, emphasis, code, link, a number rounded to
//! its uncertainty). The report is built once as blocks and rendered twice, by [`markdown`]
//! and [`html`]; text is escaped only there, by [`escape_html`] and [`markdown_cell`].

use crate::audit::rounding::pm;

/// A piece of running text.
#[derive(Debug, Clone, PartialEq)]
pub enum Span {
    Text(String),
    Strong(String),
    Emph(String),
    Code(String),
    /// A link to an anchor or a file of the report.
    Link {
        text: String,
        target: String,
    },
    /// `value ± uncertainty` rounded to the uncertainty ([`pm`]).
    Number {
        value: f64,
        uncertainty: f64,
    },
}

/// Text.
pub fn text(s: impl Into<String>) -> Span {
    Span::Text(s.into())
}

/// Strong text.
pub fn strong(s: impl Into<String>) -> Span {
    Span::Strong(s.into())
}

/// Emphasised text.
pub fn emph(s: impl Into<String>) -> Span {
    Span::Emph(s.into())
}

/// Code.
pub fn code(s: impl Into<String>) -> Span {
    Span::Code(s.into())
}

/// A link with `text` to `target`.
pub fn link(text: impl Into<String>, target: impl Into<String>) -> Span {
    Span::Link {
        text: text.into(),
        target: target.into(),
    }
}

/// A number rounded to its uncertainty.
pub fn number(value: f64, uncertainty: f64) -> Span {
    Span::Number { value, uncertainty }
}

/// A table cell, a paragraph, a list item: spans in a row.
pub type Spans = Vec<Span>;

/// One row of a table, with an optional class (HTML only: the verdict's colour).
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow {
    pub class: Option<&'static str>,
    pub cells: Vec<Spans>,
}

/// A table: a header and rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub header: Vec<&'static str>,
    pub rows: Vec<TableRow>,
}

impl Table {
    /// An empty table with this header.
    pub fn new(header: &[&'static str]) -> Table {
        Table {
            header: header.to_vec(),
            rows: Vec::new(),
        }
    }

    /// Adds a row of plain-text cells.
    pub fn row<S: Into<String>>(&mut self, cells: impl IntoIterator<Item = S>) {
        self.rows.push(TableRow {
            class: None,
            cells: cells.into_iter().map(|c| vec![text(c)]).collect(),
        });
    }
}

/// A block of the document.
#[derive(Debug, Clone, PartialEq)]
pub enum Block {
    /// A heading of `level` (1 or 2), with its anchor when linked to.
    Heading {
        level: usize,
        anchor: Option<String>,
        text: String,
    },
    Paragraph(Spans),
    List(Vec<Spans>),
    Table(Table),
    /// A figure of the report (`NAME.svg`): its SVG inline in HTML, linked in Markdown, or why
    /// it was not drawn. `anchor` is false for a second showing of a figure.
    Figure {
        name: String,
        svg: Result<String, String>,
        anchor: bool,
    },
    /// Blocks grouped under an id (`<section>` or `<nav>` in HTML; the blocks alone in
    /// Markdown).
    Group {
        tag: &'static str,
        id: &'static str,
        blocks: Vec<Block>,
    },
    /// A part rendered before, from blocks, kept in both renderings (a run's findings, as
    /// `run.json` records them for `report --from`).
    Rendered(Rendered),
}

/// Both renderings of a list of blocks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rendered {
    pub markdown: String,
    pub html: String,
}

impl Rendered {
    /// Renders `blocks` both ways.
    pub fn of(blocks: &[Block]) -> Rendered {
        Rendered {
            markdown: markdown(blocks),
            html: html(blocks),
        }
    }
}

/// A level-2 heading with its anchor.
pub fn heading(title: &str) -> Block {
    Block::Heading {
        level: 2,
        anchor: Some(anchor(title)),
        text: title.into(),
    }
}

/// A level-2 heading without an anchor.
pub fn subheading(title: &str) -> Block {
    Block::Heading {
        level: 2,
        anchor: None,
        text: title.into(),
    }
}

/// The anchor of a heading: its letters, digits and spaces, spaces as `-`, lower case.
pub fn anchor(title: &str) -> String {
    title
        .chars()
        .filter(|c| c.is_ascii_alphanumeric() || *c == ' ')
        .collect::<String>()
        .trim()
        .replace(' ', "-")
        .to_lowercase()
}

/// `&`, `<`, `>` and `"` as HTML entities: the one escape of the report.
pub fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A table cell's text in Markdown: a `|` would end the cell.
pub fn markdown_cell(s: &str) -> String {
    s.replace('|', "\\|")
}

fn span_markdown(s: &Span) -> String {
    match s {
        Span::Text(t) => t.clone(),
        Span::Strong(t) => format!("**{t}**"),
        Span::Emph(t) => format!("*{t}*"),
        Span::Code(t) => format!("`{t}`"),
        Span::Link { text, target } => format!("[{text}]({target})"),
        Span::Number { value, uncertainty } => pm(*value, *uncertainty),
    }
}

fn span_html(s: &Span) -> String {
    match s {
        Span::Text(t) => escape_html(t),
        Span::Strong(t) => format!("<b>{}</b>", escape_html(t)),
        Span::Emph(t) => format!("<i>{}</i>", escape_html(t)),
        Span::Code(t) => format!("<code>{}</code>", escape_html(t)),
        Span::Link { text, target } => {
            format!(
                "<a href=\"{}\">{}</a>",
                escape_html(target),
                escape_html(text)
            )
        }
        Span::Number { value, uncertainty } => escape_html(&pm(*value, *uncertainty)),
    }
}

fn spans_markdown(spans: &[Span]) -> String {
    spans.iter().map(span_markdown).collect()
}

fn spans_html(spans: &[Span]) -> String {
    spans.iter().map(span_html).collect()
}

/// The blocks as Markdown, each followed by a blank line.
pub fn markdown(blocks: &[Block]) -> String {
    let mut out = String::new();
    for b in blocks {
        match b {
            Block::Heading { level, text, .. } => {
                out.push_str(&format!("{} {text}\n\n", "#".repeat(*level)));
            }
            Block::Paragraph(spans) => out.push_str(&format!("{}\n\n", spans_markdown(spans))),
            Block::List(items) => {
                for item in items {
                    out.push_str(&format!("- {}\n", spans_markdown(item)));
                }
                out.push('\n');
            }
            Block::Table(t) => {
                out.push_str(&format!("| {} |\n", t.header.join(" | ")));
                out.push_str(&format!("|{}\n", "---|".repeat(t.header.len())));
                for r in &t.rows {
                    let cells: Vec<String> = r
                        .cells
                        .iter()
                        .map(|c| markdown_cell(&spans_markdown(c)))
                        .collect();
                    out.push_str(&format!("| {} |\n", cells.join(" | ")));
                }
                out.push('\n');
            }
            Block::Figure { name, svg, anchor } => match svg {
                Ok(_) if *anchor => {
                    out.push_str(&format!("<a id=\"{name}\"></a>\n![{name}]({name}.svg)\n\n"))
                }
                Ok(_) => out.push_str(&format!("![{name}]({name}.svg)\n\n")),
                Err(e) => out.push_str(&format!("- {name}: not drawn ({e})\n\n")),
            },
            Block::Group { blocks, .. } => out.push_str(&markdown(blocks)),
            Block::Rendered(r) => out.push_str(&r.markdown),
        }
    }
    out
}

/// The blocks as an HTML fragment.
pub fn html(blocks: &[Block]) -> String {
    let mut out = String::new();
    for b in blocks {
        match b {
            Block::Heading {
                level,
                anchor,
                text,
            } => {
                let id = anchor
                    .as_ref()
                    .map_or(String::new(), |a| format!(" id=\"{}\"", escape_html(a)));
                out.push_str(&format!("<h{level}{id}>{}</h{level}>\n", escape_html(text)));
            }
            Block::Paragraph(spans) => out.push_str(&format!("<p>{}</p>\n", spans_html(spans))),
            Block::List(items) => {
                out.push_str("<ul>");
                for item in items {
                    out.push_str(&format!("<li>{}</li>", spans_html(item)));
                }
                out.push_str("</ul>\n");
            }
            Block::Table(t) => {
                out.push_str("<table><tr>");
                for h in &t.header {
                    out.push_str(&format!("<th>{}</th>", escape_html(h)));
                }
                out.push_str("</tr>\n");
                for r in &t.rows {
                    let class = r.class.map_or(String::new(), |c| format!(" class=\"{c}\""));
                    out.push_str(&format!("<tr{class}>"));
                    for c in &r.cells {
                        out.push_str(&format!("<td>{}</td>", spans_html(c)));
                    }
                    out.push_str("</tr>\n");
                }
                out.push_str("</table>\n");
            }
            Block::Figure { name, svg, anchor } => {
                let id = if *anchor {
                    format!(" id=\"{name}\"")
                } else {
                    String::new()
                };
                match svg {
                    Ok(svg) => out.push_str(&format!("<figure{id}>{svg}</figure>\n")),
                    Err(e) => out.push_str(&format!(
                        "<p{id}>{name}: not drawn ({})</p>\n",
                        escape_html(e)
                    )),
                }
            }
            Block::Group { tag, id, blocks } => {
                out.push_str(&format!("<{tag} id=\"{id}\">{}</{tag}>\n", html(blocks)));
            }
            Block::Rendered(r) => out.push_str(&r.html),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One block list, two renderings: the same words, escaped for each.
    #[test]
    fn a_table_renders_to_markdown_and_html() {
        let mut t = Table::new(&["claim", "value"]);
        t.rows.push(TableRow {
            class: Some("reproduced"),
            cells: vec![
                vec![code("a.b"), text(" |S_l| < 1")],
                vec![number(1288.3, 355.0)],
            ],
        });
        let blocks = [
            heading("Fig. 3: a & b"),
            Block::Paragraph(vec![strong("Lead."), text(" x < y")]),
            Block::Table(t),
        ];
        assert_eq!(
            markdown(&blocks),
            "## Fig. 3: a & b\n\n**Lead.** x < y\n\n| claim | value |\n|---|---|\n| `a.b` \\|S_l\\| < 1 | 1290 ± 360 |\n\n"
        );
        assert_eq!(
            html(&blocks),
            "<h2 id=\"fig-3-a--b\">Fig. 3: a &amp; b</h2>\n<p><b>Lead.</b> x &lt; y</p>\n<table><tr><th>claim</th><th>value</th></tr>\n<tr class=\"reproduced\"><td><code>a.b</code> |S_l| &lt; 1</td><td>1290 ± 360</td></tr>\n</table>\n"
        );
    }

    #[test]
    fn a_figure_not_drawn_says_why() {
        let f = [Block::Figure {
            name: "fig3b".into(),
            svg: Err("no <data>".into()),
            anchor: true,
        }];
        assert_eq!(markdown(&f), "- fig3b: not drawn (no <data>)\n\n");
        assert_eq!(
            html(&f),
            "<p id=\"fig3b\">fig3b: not drawn (no &lt;data&gt;)</p>\n"
        );
    }
}
