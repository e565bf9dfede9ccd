//! The kinds of file zmp writes, each told by its first and last bytes, so that `--force`
//! (`overwrite=True`) replaces only a finished file of the kind being written: a log only
//! over a finished log, never over a scenario, a notes file or a log a killed run left.

use std::io::{Read, Seek, SeekFrom};
use std::path::Path;

/// A kind of output file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileKind {
    /// An MCAP log (`zmp run -o`, `recover -o`, Python's `mcap=`).
    Mcap,
    /// A sweep's CSV (`zmp sweep -o`).
    Csv,
    /// An SVG figure.
    Svg,
    /// A PNG figure.
    Png,
}

/// The bytes a PNG file ends with: its `IEND` chunk (length 0, type, CRC).
const PNG_END: &[u8] = b"\0\0\0\0IEND\xae\x42\x60\x82";
const PNG_MAGIC: &[u8] = b"\x89PNG\r\n\x1a\n";
/// The first cells of a sweep's header row ([`crate::sweep::Row::header`]).
const CSV_HEAD: &[u8] = b"index,seed";
/// How many bytes of each end are read.
const ENDS: usize = 64;

impl FileKind {
    /// The kind of a figure by its extension (`.svg`, `.png`), if it is one.
    pub fn of_image(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_str()?;
        if ext.eq_ignore_ascii_case("svg") {
            Some(Self::Svg)
        } else if ext.eq_ignore_ascii_case("png") {
            Some(Self::Png)
        } else {
            None
        }
    }

    /// Its name in messages.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mcap => "MCAP log",
            Self::Csv => "sweep CSV",
            Self::Svg => "SVG figure",
            Self::Png => "PNG figure",
        }
    }

    /// What "finished" means for it, for messages.
    pub fn finished_means(self) -> &'static str {
        match self {
            Self::Mcap => "an MCAP file starts and ends with the MCAP magic bytes",
            Self::Csv => "a sweep's CSV starts with its `index,seed` header and ends a line",
            Self::Svg => "an SVG file starts with `<svg` or `<?xml` and ends with `</svg>`",
            Self::Png => "a PNG file starts with the PNG signature and ends with `IEND`",
        }
    }

    /// The suffix of its temporary name after `.partial` (an image's encoder picks the format
    /// by the extension).
    pub(crate) fn temp_suffix(self) -> &'static str {
        match self {
            Self::Svg => ".svg",
            Self::Png => ".png",
            Self::Mcap | Self::Csv => "",
        }
    }

    /// Whether the file at `path` is a finished file of this kind, from its first and last
    /// `ENDS` bytes.
    pub fn is_finished(self, path: &Path) -> std::io::Result<bool> {
        let mut file = std::fs::File::open(path)?;
        let len = file.metadata()?.len();
        let mut head = vec![0; usize::try_from(len.min(ENDS as u64)).unwrap_or(ENDS)];
        file.read_exact(&mut head)?;
        let back = len.min(ENDS as u64);
        file.seek(SeekFrom::Start(len - back))?;
        let mut tail = vec![0; usize::try_from(back).unwrap_or(ENDS)];
        file.read_exact(&mut tail)?;
        Ok(self.ends_fit(&head, &tail))
    }

    fn ends_fit(self, head: &[u8], tail: &[u8]) -> bool {
        match self {
            Self::Mcap => head.starts_with(mcap::MAGIC) && tail.ends_with(mcap::MAGIC),
            Self::Csv => head.starts_with(CSV_HEAD) && tail.ends_with(b"\n"),
            Self::Svg => {
                let end = tail.trim_ascii_end();
                (head.starts_with(b"<svg") || head.starts_with(b"<?xml"))
                    && end.ends_with(b"</svg>")
            }
            Self::Png => head.starts_with(PNG_MAGIC) && tail.ends_with(PNG_END),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_kind_knows_its_finished_files_and_no_other() {
        let dir = tempfile::tempdir().unwrap();
        let cases: [(FileKind, &[u8]); 4] = [
            (FileKind::Mcap, b"\x89MCAP0\r\n...records...\x89MCAP0\r\n"),
            (FileKind::Csv, b"index,seed,gain\n0,1,5\n"),
            (FileKind::Svg, b"<svg width=\"1\">\n</svg>\n"),
            (
                FileKind::Png,
                b"\x89PNG\r\n\x1a\n...\0\0\0\0IEND\xae\x42\x60\x82",
            ),
        ];
        for (i, (kind, bytes)) in cases.iter().enumerate() {
            let path = dir.path().join(format!("f{i}"));
            std::fs::write(&path, bytes).unwrap();
            for (other, _) in &cases {
                assert_eq!(
                    other.is_finished(&path).unwrap(),
                    kind == other,
                    "{kind:?} {other:?}"
                );
            }
            // Cut short: not finished.
            std::fs::write(&path, &bytes[..bytes.len() - 2]).unwrap();
            assert!(!kind.is_finished(&path).unwrap(), "{kind:?} cut");
        }
        let empty = dir.path().join("empty");
        std::fs::write(&empty, "").unwrap();
        assert!(!FileKind::Mcap.is_finished(&empty).unwrap());
    }
}
