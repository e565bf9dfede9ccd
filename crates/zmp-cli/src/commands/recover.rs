//! `zmp recover`: a log cut short rewritten as a finished one ([`zmp_scenario::recover()`]).

use std::path::Path;

use crate::exit::Failure;

/// Recovers `input` into `output` and says what was kept.
pub fn recover(input: &Path, output: &Path, force: bool) -> Result<(), Failure> {
    let r = zmp_scenario::recover(input, output, force)?;
    let s = &r.scan;
    println!(
        "{}: kept {} messages in {} chunks ({} channels, {} attachments, {} metadata records), \
         {} of {} bytes",
        output.display(),
        s.messages,
        s.chunks,
        r.channels,
        r.attachments,
        r.metadata,
        s.kept,
        s.size
    );
    match &s.cut {
        Some(cut) => println!("the input was cut {cut}; the rest is left out"),
        None => println!("the input was a finished log: nothing was cut"),
    }
    Ok(())
}
