//! Regression (issue 12): `Table::write_csv` flushes its writer and reports
//! the flush's error, so a buffered file whose last write fails is not
//! reported as written.

use std::io::{self, BufWriter, Write};

use selfmotion_sim::Table;

/// Accepts every write into `data`; `flush` fails when `fail_flush`, `write`
/// fails when `fail_write`.
#[derive(Default)]
struct Sink {
    data: Vec<u8>,
    fail_write: bool,
    fail_flush: bool,
    flushes: usize,
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        if self.fail_write {
            return Err(io::Error::other("disk full"));
        }
        self.data.extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        self.flushes += 1;
        if self.fail_flush {
            return Err(io::Error::other("flush failed"));
        }
        Ok(())
    }
}

/// `table()` as CSV.
const CSV: &str = "t,x\n0.0,0.1\n0.01,0.3333333333333333\n";

fn table() -> Table {
    let mut t = Table::new(vec!["t".into(), "x".into()]);
    t.push(vec![0.0, 0.1]).unwrap();
    t.push(vec![0.01, 1.0 / 3.0]).unwrap();
    t
}

#[test]
fn write_csv_writes_every_row_and_flushes() {
    let mut sink = Sink::default();
    table().write_csv(&mut sink).unwrap();
    assert_eq!(sink.flushes, 1);
    let text = String::from_utf8(sink.data).unwrap();
    assert_eq!(text, CSV);
}

#[test]
fn a_failing_flush_is_reported() {
    let mut sink = Sink {
        fail_flush: true,
        ..Sink::default()
    };
    let err = table().write_csv(&mut sink).unwrap_err();
    assert_eq!(err.to_string(), "flush failed");
}

#[test]
fn a_buffered_write_that_fails_only_on_flush_is_reported() {
    // The table fits in BufWriter's buffer, so every write of write_csv
    // succeeds and the inner writer is first called by the flush: without
    // it the error would surface only in BufWriter's drop, which ignores it.
    let sink = Sink {
        fail_write: true,
        ..Sink::default()
    };
    let mut buffered = BufWriter::new(sink);
    let err = table().write_csv(&mut buffered).unwrap_err();
    assert_eq!(err.to_string(), "disk full");
    let mut passes = BufWriter::new(Sink::default());
    table().write_csv(&mut passes).unwrap();
    assert!(
        passes.buffer().is_empty(),
        "everything reached the inner writer"
    );
    assert_eq!(passes.get_ref().data, CSV.as_bytes());
}
