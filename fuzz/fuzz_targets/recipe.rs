#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    // TOML text, parsed as the CLI parses a recipe file, then checked and evaluated.
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(recipe) = toml::from_str::<wangnoise::compose::Recipe>(text) {
            wangnoise::compose::fuzz_recipe(&recipe);
        }
    }
});
