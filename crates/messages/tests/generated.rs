//! Golden test (issue 15): the committed `schemas/` files are exactly what the messages' one
//! definition generates, so a change to a message that forgets to regenerate them fails here.
//! `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated` rewrites them.

use std::path::Path;

#[test]
fn committed_schemas_are_what_the_definitions_generate() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let bless = std::env::var_os("LASHSIM_BLESS").is_some();
    let mut stale = Vec::new();
    for (path, want) in lashsim_messages::generate::files() {
        let file = root.join(&path);
        let have = std::fs::read_to_string(&file).unwrap_or_default();
        if have != want {
            if bless {
                std::fs::write(&file, &want).unwrap();
            } else {
                stale.push(path);
            }
        }
    }
    assert!(
        stale.is_empty(),
        "{} differ from what crates/messages generates; run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated` \
         and commit them",
        stale.join(", ")
    );
}
