//! `kinetostat inspect`: a short summary of a run file, read back with the `mcap` crate.

use crate::error::{Error, Result};
use std::fmt::Write as _;
use std::path::Path;

/// A summary of an MCAP file: channels, schemas, message counts, time range, metadata.
pub fn inspect(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let bad = |m: String| Error::ReadLog {
        path: path.to_path_buf(),
        message: m,
    };
    if !bytes.starts_with(mcap::MAGIC) {
        return Err(bad(
            "it is not an MCAP file (it does not begin with MCAP's magic bytes); inspect reads the .mcap files simulate writes".into(),
        ));
    }
    let summary = match mcap::Summary::read(&bytes) {
        Ok(Some(s)) => s,
        failed => {
            // A run that never finished its file: say what can still be read.
            let scan = crate::output::recover::scan(&bytes, &mut |_| Ok(()))?;
            if scan.messages > 0 || !scan.finished {
                return Err(bad(format!(
                    "unfinished run file: {} messages readable{} ({}; {}); `kinetostat recover {}` makes it whole",
                    scan.messages,
                    scan.last_time
                        .map(|t| format!(" up to t = {t:.6} s"))
                        .unwrap_or_default(),
                    if scan.finished {
                        "its summary is damaged".to_string()
                    } else {
                        "it has no summary: the run that wrote it did not finish".to_string()
                    },
                    scan.cut.as_deref().unwrap_or("its data section is whole"),
                    path.display()
                )));
            }
            return Err(bad(match failed {
                Err(e) => format!("it is an MCAP file, but not a readable one: {e}"),
                _ => "the file has no summary section (was it finished?)".into(),
            }));
        }
    };
    let mut s = String::new();
    let _ = writeln!(s, "{}: {} bytes", path.display(), bytes.len());
    if let Some(st) = &summary.stats {
        let _ = writeln!(
            s,
            "  {} messages on {} channels, {} schemas, {} chunks, {} attachments, {} metadata records",
            st.message_count,
            st.channel_count,
            st.schema_count,
            st.chunk_count,
            st.attachment_count,
            st.metadata_count
        );
        let _ = writeln!(
            s,
            "  time range: {:.6} s to {:.6} s",
            st.message_start_time as f64 * 1e-9,
            st.message_end_time as f64 * 1e-9
        );
    }
    let mut channels: Vec<_> = summary.channels.values().collect();
    channels.sort_by_key(|c| c.id);
    let _ = writeln!(
        s,
        "  {:<28} {:<10} {:<28} {:>9}",
        "topic", "encoding", "schema", "messages"
    );
    for c in channels {
        let count = summary
            .stats
            .as_ref()
            .and_then(|st| st.channel_message_counts.get(&c.id).copied())
            .unwrap_or(0);
        let schema = c.schema.as_ref().map(|x| x.name.as_str()).unwrap_or("-");
        let _ = writeln!(
            s,
            "  {:<28} {:<10} {:<28} {:>9}",
            c.topic, c.message_encoding, schema, count
        );
    }
    for a in &summary.attachment_indexes {
        let _ = writeln!(
            s,
            "  attachment: {} ({}, {} bytes)",
            a.name, a.media_type, a.data_size
        );
    }
    for idx in &summary.metadata_indexes {
        let m = mcap::read::metadata(&bytes, idx)
            .map_err(|e| bad(format!("metadata record \"{}\": {e}", idx.name)))?;
        let _ = writeln!(s, "  metadata \"{}\":", m.name);
        for (k, v) in &m.metadata {
            let _ = writeln!(s, "    {k} = {v}");
        }
    }
    Ok(s)
}
