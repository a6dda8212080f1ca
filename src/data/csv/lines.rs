//! Line numbers of CSV records, as a text editor shows them: the physical line of the
//! file, from 1, blank lines counted, a record that spans lines (a quoted line break) at
//! the line it starts on.
//!
//! The csv crate's `Position::line()` is the line where it began reading the record, before
//! the blank lines it skips: a record after two blank lines is reported two lines early (the
//! records after it are right again). So every reader takes the record's
//! *byte* offset from the csv reader instead and turns it into a line here. The reader's
//! offset is where it began reading, before any blank lines it then skipped; those are
//! skipped here too. `stow` reads no comment lines (a `#` line is a record like any other).
//!
//! [`LineCounter`] counts incrementally (each byte once, for a reader that numbers every
//! row); [`line_of_record`] scans from the start (for one message).

/// Line numbers of records whose offsets come in increasing order.
pub struct LineCounter<'a> {
    bytes: &'a [u8],
    /// Offset up to which newlines have been counted.
    scanned: usize,
    /// Line number at `scanned`.
    line: u64,
}

impl<'a> LineCounter<'a> {
    /// A counter at the start of `bytes` (line 1).
    pub fn new(bytes: &'a [u8]) -> Self {
        LineCounter { bytes, scanned: 0, line: 1 }
    }

    /// The line of the record whose reading starts at `offset`; successive calls must not
    /// decrease the offset (an earlier offset is treated as the last one).
    pub fn line_of_record_at(&mut self, offset: usize) -> u64 {
        let offset = offset.clamp(self.scanned, self.bytes.len());
        self.line += count_newlines(&self.bytes[self.scanned..offset]);
        let mut position = offset;
        while let Some(&byte) = self.bytes.get(position) {
            match byte {
                b'\n' => self.line += 1,
                b'\r' => {}
                _ => break,
            }
            position += 1;
        }
        self.scanned = position;
        self.line
    }
}

/// The number of `\n` bytes, counted in chunks with a byte-wide accumulator (which the
/// compiler vectorises) because a counter may scan the whole input.
pub fn count_newlines(bytes: &[u8]) -> u64 {
    bytes
        .chunks(255)
        .map(|chunk| u64::from(chunk.iter().fold(0_u8, |count, &byte| count + u8::from(byte == b'\n'))))
        .sum()
}

/// The line of the record whose reading starts at `offset` (one scan from the start; for
/// messages, not for every row).
pub fn line_of_record(bytes: &[u8], offset: usize) -> u64 {
    LineCounter::new(bytes).line_of_record_at(offset)
}

/// The 1-based line of a byte offset itself, as an editor counts (no blank lines skipped).
pub fn line_of_offset(bytes: &[u8], offset: usize) -> u64 {
    1 + count_newlines(&bytes[..offset.min(bytes.len())])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_numbers_count_blank_lines_and_crlf() {
        let text = b"a\r\n\r\nb\n\n\nc";
        let mut counter = LineCounter::new(text);
        assert_eq!(counter.line_of_record_at(0), 1);
        assert_eq!(counter.line_of_record_at(3), 3);
        assert_eq!(counter.line_of_record_at(7), 6);
        assert_eq!(count_newlines(&[b'\n'; 1000]), 1000);
        assert_eq!(line_of_offset(b"a\n\nb\n", 3), 3);
        assert_eq!(line_of_record(b"a\n\nb\n", 2), 3);
    }

    /// Why the readers do not use the csv crate's own line count: it leaves out the blank
    /// lines it skips, where the byte offsets give the line an editor shows.
    #[test]
    fn the_csv_crates_line_count_skips_blank_lines_and_ours_does_not() {
        let text = b"t,x\n0,1\n\n\n1,2\n# a comment\n2,3\n";
        let mut reader = csv::ReaderBuilder::new().has_headers(true).flexible(true).from_reader(&text[..]);
        let mut counter = LineCounter::new(text);
        let found: Vec<(u64, u64)> = reader
            .records()
            .map(|record| {
                let position = record.expect("a record").position().expect("a position").clone();
                (position.line(), counter.line_of_record_at(position.byte() as usize))
            })
            .collect();
        // The csv crate: 2, 3, 6, 7 (the line where it began reading, the first blank one);
        // the file: 2, 5, 6 (a comment line is a record), 7.
        assert_eq!(found.iter().map(|(csv, _)| *csv).collect::<Vec<_>>(), [2, 3, 6, 7]);
        assert_eq!(found.iter().map(|(_, ours)| *ours).collect::<Vec<_>>(), [2, 5, 6, 7]);
    }
}
