//! A self-contained HTML page: sections of figures, parameter blocks and tables of numbers.

pub struct Gallery {
    title: String,
    sections: Vec<Section>,
}

pub struct Section {
    title: String,
    intro: String,
    body: String,
    table: Vec<Vec<String>>,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

fn figure_html(class: &str, src: &str, href: &str, caption: &str) -> String {
    let class = if class.is_empty() { String::new() } else { format!(" class=\"{class}\"") };
    format!(
        "<figure{class}><a href=\"{}\"><img src=\"{}\" loading=\"lazy\"></a><figcaption>{}</figcaption></figure>\n",
        esc(href),
        esc(src),
        esc(caption)
    )
}

impl Section {
    pub fn new(title: &str, intro: &str) -> Self {
        Section { title: title.into(), intro: intro.into(), body: String::new(), table: Vec::new() }
    }
    pub fn figure(&mut self, src: &str, caption: &str) {
        self.figure_link(src, src, caption);
    }
    /// A figure whose picture links to another file (e.g. a 16-bit map behind its preview).
    pub fn figure_link(&mut self, src: &str, href: &str, caption: &str) {
        self.body.push_str(&figure_html("", src, href, caption));
    }
    pub fn wide_figure(&mut self, src: &str, caption: &str) {
        self.body.push_str(&figure_html("wide", src, src, caption));
    }
    /// Figures side by side, sharing the page's width: `(src, caption)` each.
    pub fn side_by_side(&mut self, figures: &[(&str, &str)]) {
        self.body.push_str("<div class=\"row\">");
        for (src, caption) in figures {
            self.body.push_str(&figure_html("", src, src, caption));
        }
        self.body.push_str("</div>\n");
    }
    /// Small captioned figures that wrap across the page's width: `(src, caption)` each.
    pub fn thumbnails(&mut self, figures: &[(String, String)]) {
        self.body.push_str("<div class=\"thumbs\">");
        for (src, caption) in figures {
            self.body.push_str(&figure_html("", src, src, caption));
        }
        self.body.push_str("</div>\n");
    }
    /// Raw HTML (inline SVG plots, image grids), trusted: written by the demo itself.
    pub fn html(&mut self, raw: &str) {
        self.body.push_str(raw);
        self.body.push('\n');
    }
    pub fn params(&mut self, json: &str) {
        self.body.push_str(&format!("<details><summary>parameters</summary><pre>{}</pre></details>\n", esc(json)));
    }
    pub fn table_header(&mut self, cols: &[&str]) {
        self.table.push(cols.iter().map(|s| s.to_string()).collect());
    }
    pub fn row(&mut self, cells: &[String]) {
        self.table.push(cells.to_vec());
    }
}

impl Gallery {
    pub fn new(title: &str) -> Self {
        Gallery { title: title.into(), sections: Vec::new() }
    }
    pub fn push(&mut self, s: Section) {
        self.sections.push(s);
    }
    pub fn html(&self) -> String {
        let mut h = format!(
            "<!doctype html><html><head><meta charset=\"utf-8\"><title>{0}</title><style>\
             body{{font-family:system-ui,sans-serif;margin:2em;max-width:1400px;color:#222}}\
             figure{{display:inline-block;margin:0 1em 1em 0;vertical-align:top;max-width:420px}}\
             figure img{{width:100%;image-rendering:pixelated;border:1px solid #ccc}}\
             figure.wide{{display:block;max-width:100%}}\
             .row{{display:flex;gap:1em}}.row figure{{flex:1;max-width:none;margin:0 0 1em 0}}\
             .thumbs figure{{max-width:300px}}\
             figure.wide img,.row img{{image-rendering:auto}}\
             figcaption{{font-size:0.85em;color:#555}}\
             table{{border-collapse:collapse;margin:1em 0}}td,th{{border:1px solid #ccc;padding:0.3em 0.7em;text-align:right}}\
             th{{background:#f3f3f3}}pre{{background:#f7f7f7;padding:0.5em}}</style></head><body>\
             <h1>{0}</h1><p>Non-periodic procedural noise from Wang tile maps, after Kirillov, \
             \"Non-periodic Tiling of Procedural Noise Functions\" (2018). Every image here was written by \
             <code>wangnoise demo</code>; maps have JSON sidecars beside them.</p><ul>",
            esc(&self.title)
        );
        for (i, s) in self.sections.iter().enumerate() {
            h.push_str(&format!("<li><a href=\"#s{i}\">{}</a></li>", esc(&s.title)));
        }
        h.push_str("</ul>");
        for (i, s) in self.sections.iter().enumerate() {
            h.push_str(&format!("<section id=\"s{i}\"><h2>{}</h2><p>{}</p>\n{}", esc(&s.title), esc(&s.intro), s.body));
            if let Some((head, rows)) = s.table.split_first() {
                h.push_str("<table><tr>");
                for c in head {
                    h.push_str(&format!("<th>{}</th>", esc(c)));
                }
                h.push_str("</tr>");
                for r in rows {
                    h.push_str("<tr>");
                    for c in r {
                        h.push_str(&format!("<td>{}</td>", esc(c)));
                    }
                    h.push_str("</tr>");
                }
                h.push_str("</table>");
            }
            h.push_str("</section>\n");
        }
        h.push_str("</body></html>\n");
        h
    }
}
