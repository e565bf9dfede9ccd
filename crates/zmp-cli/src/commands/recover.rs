//! `zmp recover`: a log cut short or damaged rewritten as a finished one, every whole chunk
//! kept ([`zmp_scenario::recover()`]); it says how many chunks and messages it kept and lost,
//! and fails (exit 1, nothing written) when no message can be kept.

use std::path::Path;

use crate::exit::Failure;

/// Recovers `input` into `output` and says what was kept and what was lost.
pub fn recover(input: &Path, output: &Path, force: bool) -> Result<(), Failure> {
    let r = zmp_scenario::recover(input, output, force)?;
    let s = &r.scan;
    println!(
        "{}: kept {} messages in {} chunks ({} channels, {} attachments, {} metadata records), \
         {} of {} bytes",
        output.display(),
        s.messages - r.orphans,
        s.chunks,
        r.channels,
        r.attachments,
        r.metadata,
        s.kept,
        s.size
    );
    if !s.damaged.is_empty() || r.orphans > 0 {
        let lost = s.lost().map_or_else(
            || "an unknown number of".to_owned(),
            |n| (n + r.orphans).to_string(),
        );
        println!(
            "lost {lost} messages: {} damaged part(s) left out{}",
            s.damaged.len(),
            if r.orphans > 0 {
                format!(", {} messages on a channel never declared", r.orphans)
            } else {
                String::new()
            }
        );
        for d in &s.damaged {
            let n = d
                .messages
                .map_or_else(|| "? messages".to_owned(), |n| format!("{n} messages"));
            println!("  at byte {} ({} bytes, {n}): {}", d.offset, d.bytes, d.why);
        }
    }
    match &s.cut {
        Some(cut) => println!("the input was cut {cut}; the rest is left out"),
        None if s.damaged.is_empty() => println!("the input was a finished log: nothing was cut"),
        None => println!("the input was a finished log apart from the damage above"),
    }
    Ok(())
}
