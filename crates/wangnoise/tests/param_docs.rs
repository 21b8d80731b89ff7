//! docs/noises.md holds the parameter table as `wangnoise::params::markdown_table` writes it.
//! Run with `WANGNOISE_BLESS=1` to rewrite the block after changing the table.

const BEGIN: &str = "<!-- parameter table: generated from wangnoise::params::PARAMS -->\n";
const END: &str = "<!-- end of parameter table -->";

#[test]
fn the_docs_show_the_parameter_table() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/noises.md");
    let text = std::fs::read_to_string(path).unwrap();
    let start = text.find(BEGIN).expect("docs/noises.md has the table's begin marker") + BEGIN.len();
    let end = start + text[start..].find(END).expect("and its end marker");
    let table = wangnoise::params::markdown_table();
    if text[start..end] != table {
        if std::env::var_os("WANGNOISE_BLESS").is_some() {
            std::fs::write(path, format!("{}{table}{}", &text[..start], &text[end..])).unwrap();
        } else {
            panic!("docs/noises.md's parameter table is out of date: run with WANGNOISE_BLESS=1");
        }
    }
}
