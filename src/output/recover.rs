//! `kinetostat recover`: a run file that was never finished (a run killed mid-way, a machine that
//! lost power) read as far as its bytes allow, and written again as a whole, indexed MCAP file.
//!
//! A run file is written front to back: MCAP's header, then chunks of records (schemas, channels,
//! messages) with the attachment and the metadata records between them, and, once the run ends,
//! the summary and the footer. A writer that stops without finishing leaves the last chunk with
//! its placeholder lengths and no summary, which readers that start from the footer refuse.
//! [`scan`] walks the records from the front instead: every complete chunk is decompressed
//! whole, the unfinished one as far as its compression allows (zstd and LZ4 frames up to their
//! last complete block, uncompressed data as it is), and its records up to the last complete
//! one. [`recover`] writes what it read into a new file, in the same order, with the same ids.

use crate::error::{Error, Result};
use mcap::records::{Record, op};
use std::io::Read;
use std::path::Path;

/// What [`scan`] read from a run file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scan {
    /// The file was finished: its data section ends (a Data End record) and a summary follows.
    pub finished: bool,
    /// Chunks read whole.
    pub complete_chunks: usize,
    /// The compression of the file's chunks (`"zstd"`, `"lz4"` or `""`), as the first chunk
    /// names it.
    pub compression: Option<String>,
    /// Messages read.
    pub messages: u64,
    /// The log time (s) of the first message read.
    pub first_time: Option<f64>,
    /// The log time (s) of the last message read.
    pub last_time: Option<f64>,
    /// Attachments read.
    pub attachments: usize,
    /// Metadata records read.
    pub metadata: usize,
    /// Where and why reading stopped short of a finished file (`None` for a finished one).
    pub cut: Option<String>,
}

/// The little-endian integer of `N` bytes at `pos`, if the bytes are there.
fn le(bytes: &[u8], pos: usize, n: usize) -> Option<u64> {
    let b = bytes.get(pos..pos.checked_add(n)?)?;
    Some(b.iter().rev().fold(0u64, |a, &x| (a << 8) | u64::from(x)))
}

/// Decompresses a chunk's records as far as they go: all of them when the data is whole, up to
/// the last complete block of a cut compressed stream otherwise. Returns the bytes and, when
/// they stop short of `expected` (or the stream reports an error), why.
fn decode(compression: &str, data: &[u8], expected: Option<u64>) -> (Vec<u8>, Option<String>) {
    let mut out = Vec::new();
    let outcome = match compression {
        "" => {
            out.extend_from_slice(data);
            Ok(())
        }
        "zstd" => zstd::stream::read::Decoder::new(data)
            .and_then(|mut d| d.read_to_end(&mut out).map(|_| ())),
        "lz4" => lz4::Decoder::new(data).and_then(|mut d| d.read_to_end(&mut out).map(|_| ())),
        other => {
            return (
                out,
                Some(format!(
                    "its chunks are compressed with \"{other}\", which this reader does not know"
                )),
            );
        }
    };
    let short = expected.is_some_and(|n| (out.len() as u64) < n);
    let why = match outcome {
        Err(e) => Some(format!(
            "its {} data ends inside a block ({e}): {} bytes decoded",
            if compression.is_empty() {
                "uncompressed"
            } else {
                compression
            },
            out.len()
        )),
        Ok(()) if short => Some(format!(
            "{} of its {} bytes decoded",
            out.len(),
            expected.unwrap_or(0)
        )),
        Ok(()) => None,
    };
    (out, why)
}

/// Walks the records of `bytes` (a whole chunk's, or a cut one's, decompressed), calling `each`
/// on every complete one; returns why it stopped early, if it did.
fn records<'a>(
    bytes: &'a [u8],
    each: &mut dyn FnMut(Record<'a>) -> Result<()>,
) -> Result<Option<String>> {
    let mut pos = 0;
    while pos < bytes.len() {
        let (Some(opcode), Some(len)) = (bytes.get(pos), le(bytes, pos + 1, 8)) else {
            return Ok(Some(format!("a record's header is cut at byte {pos}")));
        };
        let start = pos + 9;
        let Some(end) = usize::try_from(len)
            .ok()
            .and_then(|l| start.checked_add(l))
            .filter(|&e| e <= bytes.len())
        else {
            return Ok(Some(format!("a record is cut at byte {pos}")));
        };
        match mcap::parse_record(*opcode, &bytes[start..end]) {
            Ok(r) => each(r)?,
            Err(e) => return Ok(Some(format!("a record at byte {pos} is malformed: {e}"))),
        }
        pos = end;
    }
    Ok(None)
}

/// Reads `bytes`, a run file finished or not, calling `each` on every record it can read in
/// file order (the records inside chunks in place of the chunks). Refuses a file that is not
/// MCAP at all.
pub fn scan(bytes: &[u8], each: &mut dyn FnMut(Record<'_>) -> Result<()>) -> Result<Scan> {
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(Error::scenario(
            "the run file",
            "it is not an MCAP file (it does not begin with MCAP's magic bytes)",
        ));
    }
    let mut scan = Scan::default();
    let count = |r: &Record<'_>, scan: &mut Scan| match r {
        Record::Message { header, .. } => {
            let t = header.log_time as f64 * 1e-9;
            scan.messages += 1;
            scan.first_time.get_or_insert(t);
            scan.last_time = Some(t);
        }
        Record::Attachment { .. } => scan.attachments += 1,
        Record::Metadata(_) => scan.metadata += 1,
        _ => {}
    };
    let mut pos = mcap::MAGIC.len();
    loop {
        if pos >= bytes.len() {
            scan.cut = Some("the file ends between records, before its summary".into());
            break;
        }
        let (Some(&opcode), Some(len)) = (bytes.get(pos), le(bytes, pos + 1, 8)) else {
            scan.cut = Some(format!(
                "the file ends inside a record's header at byte {pos}"
            ));
            break;
        };
        let start = pos + 9;
        let end = usize::try_from(len)
            .ok()
            .and_then(|l| start.checked_add(l))
            .filter(|&e| e <= bytes.len());
        if opcode == op::CHUNK {
            let body = &bytes[start.min(bytes.len())..end.unwrap_or(bytes.len())];
            // The chunk's header: start and end times, uncompressed size and CRC, the
            // compression's name, then the compressed records' length and the records.
            let name_len = le(body, 28, 4).and_then(|n| usize::try_from(n).ok());
            let Some((name, data_at)) = name_len.and_then(|n| {
                let name = body.get(32..32usize.checked_add(n)?)?;
                Some((String::from_utf8_lossy(name).into_owned(), 32 + n + 8))
            }) else {
                scan.cut = Some(format!(
                    "the file ends inside the header of the chunk at byte {pos}"
                ));
                break;
            };
            scan.compression.get_or_insert_with(|| name.clone());
            let data_len = le(body, data_at - 8, 8).and_then(|n| usize::try_from(n).ok());
            let data_end = data_len
                .and_then(|n| data_at.checked_add(n))
                .filter(|&e| end.is_some() && e <= body.len());
            let whole = data_end.is_some();
            let data = &body[data_at.min(body.len())..data_end.unwrap_or(body.len())];
            let expected = le(body, 16, 8).filter(|_| whole);
            let (decoded, mut short) = decode(&name, data, expected);
            // A whole chunk's records are checked against its CRC, where it has one (after a
            // power cut a chunk can read back as zeros).
            let crc = le(body, 24, 4).unwrap_or(0) as u32;
            if whole && short.is_none() && crc != 0 && crc32fast::hash(&decoded) != crc {
                short = Some("its records do not match its CRC".into());
            }
            let mut each_counted = |r: Record<'_>| {
                count(&r, &mut scan);
                each(r)
            };
            let stop = records(&decoded, &mut each_counted)?;
            match (whole, short.or(stop)) {
                (true, None) => scan.complete_chunks += 1,
                (true, Some(why)) => {
                    scan.cut = Some(format!("the chunk at byte {pos} is damaged: {why}"));
                    break;
                }
                (false, why) => {
                    scan.cut = Some(format!(
                        "the chunk at byte {pos} is unfinished (the writer stopped inside it){}",
                        why.map(|w| format!(": {w}")).unwrap_or_default()
                    ));
                    break;
                }
            }
        } else {
            let Some(end) = end else {
                scan.cut = Some(format!("the file ends inside the record at byte {pos}"));
                break;
            };
            if opcode == op::DATA_END || opcode == op::FOOTER {
                scan.finished = true;
                break;
            }
            match mcap::parse_record(opcode, &bytes[start..end]) {
                Ok(r) => {
                    count(&r, &mut scan);
                    each(r)?;
                }
                Err(e) => {
                    scan.cut = Some(format!("the record at byte {pos} is malformed: {e}"));
                    break;
                }
            }
        }
        pos = end.unwrap_or(bytes.len());
    }
    Ok(scan)
}

/// What [`recover`] wrote.
#[derive(Clone, Debug, PartialEq)]
pub struct Recovered {
    /// What was read from the damaged file.
    pub scan: Scan,
    /// Messages read but left out because their channel was never declared in what could be
    /// read.
    pub orphans: u64,
}

impl Recovered {
    /// The messages the new file holds.
    pub fn kept(&self) -> u64 {
        self.scan.messages - self.orphans
    }
}

/// Reads the run file `input` as far as it goes ([`scan`]) and writes everything read into
/// `output`: a finished, indexed MCAP file with the same header, schemas, channels (ids kept),
/// messages in their order, attachments and metadata, and the chunks' compression.
pub fn recover(input: &Path, output: &Path) -> Result<Recovered> {
    let bytes = std::fs::read(input).map_err(|source| Error::Io {
        path: input.to_path_buf(),
        source,
    })?;
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(Error::ReadLog {
            path: input.to_path_buf(),
            message: "it is not an MCAP file (it does not begin with MCAP's magic bytes): recover reads the .mcap files simulate writes".into(),
        });
    }
    let same = match (input.canonicalize(), output.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if same {
        return Err(Error::scenario(
            "--out",
            format!(
                "{}: the recovered file must go to another file than the one read",
                output.display()
            ),
        ));
    }
    let bad = |m: String| Error::Log {
        path: output.to_path_buf(),
        message: m,
    };
    // The chunks' compression, known before the first record is written again; a file with
    // no message to keep is not written again.
    let first = scan(&bytes, &mut |_| Ok(()))?;
    if first.messages == 0 {
        return Err(Error::ReadLog {
            path: input.to_path_buf(),
            message: format!(
                "no message can be read from it, so there is nothing to recover ({})",
                first
                    .cut
                    .as_deref()
                    .unwrap_or("its data section holds none")
            ),
        });
    }
    let compression = first.compression;
    let file =
        std::fs::File::create(output).map_err(|e| bad(format!("cannot create the file: {e}")))?;
    let mut writer: Option<mcap::Writer<std::io::BufWriter<std::fs::File>>> = None;
    let mut orphans = 0;
    let mut file = Some(file);
    let options = |profile: &str, library: &str| {
        mcap::WriteOptions::new()
            .compression(match compression.as_deref() {
                Some("lz4") => Some(mcap::Compression::Lz4),
                Some("") => None,
                _ => Some(mcap::Compression::Zstd),
            })
            .compression_threads(0)
            .chunk_size(Some(1 << 20))
            .profile(profile)
            .library(library)
    };
    let mut each = |r: Record<'_>| -> Result<()> {
        let e = |e: mcap::McapError| bad(super::log::with_sources(&e));
        if writer.is_none() {
            let (profile, library) = match &r {
                Record::Header(h) => (h.profile.clone(), h.library.clone()),
                _ => (String::new(), String::new()),
            };
            let f = file.take().expect("the file is created once");
            writer = Some(
                options(&profile, &library)
                    .create(std::io::BufWriter::new(f))
                    .map_err(e)?,
            );
        }
        let w = writer.as_mut().expect("created above");
        match r {
            Record::Schema { header, data } if header.id != 0 => {
                w.add_schema_with_id(header.id, &header.name, &header.encoding, &data)
                    .map_err(e)?;
            }
            // A channel whose schema was never read is left out, with its messages.
            Record::Channel(c) => match w.add_channel_with_id(
                c.id,
                c.schema_id,
                &c.topic,
                &c.message_encoding,
                &c.metadata,
            ) {
                Err(mcap::McapError::UnknownSchema(..)) => {}
                other => {
                    other.map_err(e)?;
                }
            },
            Record::Message { header, data } => match w.write_to_known_channel(&header, &data) {
                Err(mcap::McapError::UnknownChannel(..)) => orphans += 1,
                other => other.map_err(e)?,
            },
            Record::Attachment { header, data, .. } => w
                .attach(&mcap::Attachment {
                    log_time: header.log_time,
                    create_time: header.create_time,
                    name: header.name,
                    media_type: header.media_type,
                    data,
                })
                .map_err(e)?,
            Record::Metadata(m) => w.write_metadata(&m).map_err(e)?,
            _ => {}
        }
        Ok(())
    };
    let scan = scan(&bytes, &mut each)?;
    let mut writer = match writer {
        Some(w) => w,
        None => options("", "")
            .create(std::io::BufWriter::new(
                file.take().expect("the file was not used"),
            ))
            .map_err(|e| bad(super::log::with_sources(&e)))?,
    };
    writer
        .finish()
        .map_err(|e| bad(super::log::with_sources(&e)))?;
    let mut inner = writer.into_inner();
    std::io::Write::flush(&mut inner).map_err(|e| bad(e.to_string()))?;
    Ok(Recovered { scan, orphans })
}

/// One line on what a scan found, for `recover` and `inspect`: the messages read and up to
/// which log time.
pub fn describe(scan: &Scan) -> String {
    match (scan.first_time, scan.last_time) {
        (Some(a), Some(b)) => format!(
            "{} messages readable, t = {a} s to {b} s ({} complete chunks{})",
            scan.messages,
            scan.complete_chunks,
            if scan.cut.is_some() {
                " and the unfinished rest"
            } else {
                ""
            }
        ),
        _ => "no message readable".into(),
    }
}
