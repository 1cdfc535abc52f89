//! Run logs read back with the `mcap` crate and checked against the contract: the channel table
//! in the `kinetostat::output::log` module docs, the Foxglove layout in `foxglove/`, and the in-memory
//! results of the same run.
//!
//! Every channel is protobuf. Every message is decoded with `prost-reflect` from its channel's
//! schema record, i.e. the FileDescriptorSet stored in the file, as Foxglove does; the foxglove
//! well-known messages are also decoded with `foxglove::Decode`. The kinetostat messages
//! (written by the `foxglove` derive, every double as its 8 raw bytes) are compared with the
//! in-memory run bit for bit; the foxglove well-known ones (written by prost, which omits zero
//! doubles, so −0.0 reads as +0.0) with `==`.

use foxglove::messages as fm;
use foxglove::{Decode, Encode};
use kinetostat::drive::motion::TimeFunction;
use kinetostat::drive::scenario::{Drive, Scenario};
use kinetostat::dynamics::sim::{Simulation, StepResult};
use kinetostat::error::Error;
use kinetostat::model::Model;
use kinetostat::output::log::messages as km;
use kinetostat::output::report::RunReport;
use kinetostat::reference::analytic::SeedReference;
use kinetostat::run::seed;
use kinetostat::run::{LogOptions, LogSummary, RunOptions};
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use prost_reflect::{
    DescriptorPool, DynamicMessage, Kind, MessageDescriptor, ReflectMessage, Value,
};
use std::borrow::Cow;
use std::collections::{BTreeMap, BTreeSet};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::sync::Arc;

// ---------------------------------------------------------------------------------------------
// Helpers: files, runs, reading.
// ---------------------------------------------------------------------------------------------

/// A fresh file path for one test, in a folder of this test process.
fn tmp_path(name: &str) -> PathBuf {
    // A folder per test: one test's cleanup must not remove the folder another is writing in
    // (the tests run in parallel).
    let dir =
        std::env::temp_dir().join(format!("kinetostat-mcap-log-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("cannot create the temp dir");
    let p = dir.join(format!("{name}.mcap"));
    let _ = std::fs::remove_file(&p);
    p
}

/// Removes a passing test's files (and the layouts written beside them), and the folder once
/// it is empty.
fn cleanup(paths: &[&Path]) {
    for p in paths {
        let _ = std::fs::remove_file(p);
        let _ = std::fs::remove_file(kinetostat::output::layout::layout_path(p));
        if let Some(dir) = p.parent() {
            let _ = std::fs::remove_dir(dir);
        }
    }
}

fn seed_case(dt: f64, duration: f64) -> (Model, Scenario) {
    let model = seed::model().expect("the seed model loads");
    let sc = seed::scenario(&model, dt, duration).expect("the seed scenario builds");
    (model, sc)
}

fn run_logged(
    model: &Model,
    sc: &Scenario,
    path: &Path,
    hz: Option<f64>,
    interrupt: Option<&std::sync::atomic::AtomicBool>,
) -> kinetostat::Result<(RunReport, Option<LogSummary>)> {
    kinetostat::run::simulate_with(
        Arc::new(model.clone()),
        sc.clone(),
        &RunOptions {
            at: &[],
            log: Some(LogOptions {
                path: path.to_path_buf(),
                hz,
                package_paths: vec![],
                meshes: true,
                layout: true,
                reaction_joint: None,
                display_hz: None,
                compression: Default::default(),
            }),
            interrupt,
            // Whatever else a run can do (off).
            ..Default::default()
        },
    )
}

/// The seed run (dt 1e-4, 0.5 s) logged at `hz` into a new file; returns its bytes and summary.
fn seed_file(name: &str, hz: Option<f64>) -> (PathBuf, Vec<u8>, LogSummary) {
    let (model, sc) = seed_case(1e-4, 0.5);
    let path = tmp_path(name);
    let (_, log) = run_logged(&model, &sc, &path, hz, None)
        .unwrap_or_else(|e| panic!("the seed run with a log failed: {e}"));
    let log = log.expect("a run with LogOptions returns a LogSummary");
    assert_eq!(log.path, path, "LogSummary.path is not the path asked for");
    let bytes = std::fs::read(&path).unwrap_or_else(|e| panic!("cannot read {path:?}: {e}"));
    (path, bytes, log)
}

fn summary(bytes: &[u8]) -> mcap::Summary {
    mcap::Summary::read(bytes)
        .unwrap_or_else(|e| panic!("the summary section does not parse: {e}"))
        .expect("the file has no summary section")
}

fn messages(bytes: &[u8]) -> Vec<mcap::Message<'static>> {
    mcap::MessageStream::new(bytes)
        .unwrap_or_else(|e| panic!("cannot stream the file: {e}"))
        .enumerate()
        .map(|(i, m)| m.unwrap_or_else(|e| panic!("message #{i} does not read: {e}")))
        .collect()
}

fn by_topic<'m>(
    msgs: &'m [mcap::Message<'static>],
) -> BTreeMap<String, Vec<&'m mcap::Message<'static>>> {
    let mut map: BTreeMap<String, Vec<&mcap::Message>> = BTreeMap::new();
    for m in msgs {
        map.entry(m.channel.topic.clone()).or_default().push(m);
    }
    map
}

/// The log time of the instant t, as the contract defines it: round(t·1e9) ns.
fn ns(t: f64) -> u64 {
    (t * 1e9).round() as u64
}

/// Every instant of the same run in memory, keyed by its log time.
fn in_memory(model: &Model, sc: &Scenario) -> BTreeMap<u64, StepResult> {
    let mut sim = Simulation::new(Arc::new(model.clone()), sc.clone()).expect("simulation builds");
    let mut out = BTreeMap::new();
    sim.run(|r| {
        out.insert(ns(r.time), r.clone());
        Ok(())
    })
    .expect("the in-memory run succeeds");
    out
}

const JOINTS: [&str; 4] = ["weld", "joint_a", "joint_b", "joint_d"];

/// The display topics, written at the display rate (100 Hz by default, never more often than
/// the logging rate) and at the last instant.
const DISPLAY_TOPICS: [&str; 2] = ["/loads", "/labels"];

/// Log times (ns) of the display channels of a run of `steps` steps at `dt` whose display
/// stride is `every` steps: the multiples of `every`, then the last step if it is not one
/// (`last`: the run reached its end; a failed or interrupted run has no last instant).
fn display_times(dt: f64, steps: u64, every: u64, last: bool) -> Vec<u64> {
    let mut t: Vec<u64> = (0..=steps)
        .filter(|n| n % every == 0)
        .map(|n| ns(n as f64 * dt))
        .collect();
    if last && !steps.is_multiple_of(every) {
        t.push(ns(steps as f64 * dt));
    }
    t
}

/// Topics written once per logged step for the seed run (16 of them).
fn per_step_topics() -> Vec<String> {
    let mut t: Vec<String> = ["/tf", "/joint_states"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for j in JOINTS {
        t.push(format!("/wrench/{j}"));
        t.push(format!("/analytic/{j}"));
        t.push(format!("/error/{j}"));
    }
    t.push("/analytic/lagrange".into());
    t.push("/error/lagrange".into());
    t
}

/// topic -> (schema name, schema encoding, message encoding), from the module docs' table.
fn channel_table() -> BTreeMap<String, (&'static str, &'static str, &'static str)> {
    let mut t = BTreeMap::new();
    let pb = "protobuf";
    t.insert("/tf".into(), ("foxglove.FrameTransforms", pb, pb));
    t.insert("/robot".into(), ("foxglove.SceneUpdate", pb, pb));
    t.insert("/loads".into(), ("foxglove.SceneUpdate", pb, pb));
    t.insert("/labels".into(), ("foxglove.SceneUpdate", pb, pb));
    t.insert("/joint_states".into(), ("jointstates.JointStates", pb, pb));
    for j in JOINTS {
        t.insert(format!("/wrench/{j}"), ("wrench.Wrench", pb, pb));
        t.insert(format!("/analytic/{j}"), ("wrench.Wrench", pb, pb));
        t.insert(format!("/error/{j}"), ("wrench.Wrench", pb, pb));
    }
    t.insert("/analytic/lagrange".into(), ("efforts.Efforts", pb, pb));
    t.insert("/error/lagrange".into(), ("efforts.Efforts", pb, pb));
    t.insert(
        "/robot_description".into(),
        ("robotdescription.RobotDescription", pb, pb),
    );
    t
}

// ---------------------------------------------------------------------------------------------
// Protobuf read back by the file's own schemas (prost-reflect), and exact comparison.
// ---------------------------------------------------------------------------------------------

/// The message descriptor a schema record names, loaded from the record's own
/// FileDescriptorSet (as Foxglove does): the real "decodes with that schema" check.
fn descriptor(schema: &mcap::Schema) -> MessageDescriptor {
    assert_eq!(
        schema.encoding, "protobuf",
        "schema {}: encoding {:?}, not protobuf",
        schema.name, schema.encoding
    );
    let pool = DescriptorPool::decode(&schema.data[..]).unwrap_or_else(|e| {
        panic!(
            "schema {}: the FileDescriptorSet does not load: {e}",
            schema.name
        )
    });
    pool.get_message_by_name(&schema.name).unwrap_or_else(|| {
        panic!(
            "schema {}: the descriptor set defines no message of that name (it has {:?})",
            schema.name,
            pool.all_messages()
                .map(|m| m.full_name().to_string())
                .collect::<Vec<_>>()
        )
    })
}

/// Schema id -> message descriptor, for every schema in the file's summary.
fn descriptors(s: &mcap::Summary) -> BTreeMap<u16, MessageDescriptor> {
    s.schemas
        .iter()
        .map(|(id, sch)| (*id, descriptor(sch)))
        .collect()
}

/// Decodes `data` with `desc`; the message must hold no field its schema does not define, at
/// any depth.
fn decode_pb(desc: &MessageDescriptor, data: &[u8], at: &str) -> DynamicMessage {
    let msg = DynamicMessage::decode(desc.clone(), data)
        .unwrap_or_else(|e| panic!("{at}: does not decode as {}: {e}", desc.full_name()));
    no_unknown_fields(&msg, at);
    msg
}

fn no_unknown_fields(msg: &DynamicMessage, at: &str) {
    let unknown: Vec<u32> = msg.unknown_fields().map(|f| f.number()).collect();
    assert!(
        unknown.is_empty(),
        "{at}: the {} holds field numbers {unknown:?} that its schema does not define",
        msg.descriptor().full_name()
    );
    for (f, v) in msg.fields() {
        match v {
            Value::Message(m) => no_unknown_fields(m, &format!("{at}.{}", f.name())),
            Value::List(items) => {
                for (i, x) in items.iter().enumerate() {
                    if let Value::Message(m) = x {
                        no_unknown_fields(m, &format!("{at}.{}[{i}]", f.name()));
                    }
                }
            }
            _ => {}
        }
    }
}

/// Every singular message-typed field is present, at any depth (the derive writes every nested
/// message; an absent one would be a hole in Foxglove's plots, not a zero).
fn all_submessages_present(msg: &DynamicMessage, at: &str) {
    for f in msg.descriptor().fields() {
        let Kind::Message(_) = f.kind() else {
            continue;
        };
        let here = format!("{at}.{}", f.name());
        if f.is_list() {
            for (i, x) in msg.get_field(&f).as_list().unwrap().iter().enumerate() {
                all_submessages_present(x.as_message().unwrap(), &format!("{here}[{i}]"));
            }
        } else {
            assert!(msg.has_field(&f), "{here}: the sub-message is absent");
            all_submessages_present(msg.get_field(&f).as_message().unwrap(), &here);
        }
    }
}

/// A descriptor's fields as text, `name: [repeated ]type` sorted by name, message types spelled
/// out recursively: the shape a schema promises.
fn shape(desc: &MessageDescriptor) -> String {
    let mut fields: Vec<String> = desc
        .fields()
        .map(|f| {
            let ty = match f.kind() {
                Kind::Message(m) => format!("{}{}", m.name(), shape(&m)),
                k => format!("{k:?}").to_lowercase(),
            };
            let label = if f.is_list() { "repeated " } else { "" };
            format!("{}: {label}{ty}", f.name())
        })
        .collect();
    fields.sort();
    format!("{{{}}}", fields.join(", "))
}

/// The shape of each kinetostat schema, from the structs in `kinetostat::output::log::messages`.
fn kinetostat_shapes() -> BTreeMap<&'static str, String> {
    let v3 = "Vec3{x: double, y: double, z: double}";
    let mut t = BTreeMap::new();
    t.insert(
        "wrench.Wrench",
        format!(
            "{{actuation: double, constraint_force: {v3}, constraint_torque: {v3}, \
             force: {v3}, force_world: {v3}, limit: double, torque: {v3}, torque_world: {v3}}}"
        ),
    );
    t.insert(
        "jointstates.JointStates",
        "{joints: repeated JointState{acceleration: double, effort: double, name: string, \
         position: double, velocity: double}}"
            .to_string(),
    );
    t.insert("efforts.Efforts", "{f23: double, m12: double}".to_string());
    t.insert(
        "robotdescription.RobotDescription",
        "{data: string}".to_string(),
    );
    t
}

fn field<'m>(msg: &'m DynamicMessage, name: &str, at: &str) -> Cow<'m, Value> {
    msg.get_field_by_name(name).unwrap_or_else(|| {
        panic!(
            "{at}: the {} has no field {name:?}",
            msg.descriptor().full_name()
        )
    })
}

/// A double field (an absent one reads as 0.0, as proto3 defines).
fn f64_of(msg: &DynamicMessage, name: &str, at: &str) -> f64 {
    match field(msg, name, at).as_ref() {
        Value::F64(x) => *x,
        other => panic!("{at}: field {name:?} is {other:?}, not a double"),
    }
}

fn str_of(msg: &DynamicMessage, name: &str, at: &str) -> String {
    match field(msg, name, at).as_ref() {
        Value::String(s) => s.clone(),
        other => panic!("{at}: field {name:?} is {other:?}, not a string"),
    }
}

/// A present sub-message field.
fn msg_of(msg: &DynamicMessage, name: &str, at: &str) -> DynamicMessage {
    assert!(
        msg.has_field_by_name(name),
        "{at}: the sub-message {name:?} is absent"
    );
    match field(msg, name, at).into_owned() {
        Value::Message(m) => m,
        other => panic!("{at}: field {name:?} is {other:?}, not a message"),
    }
}

fn list_of(msg: &DynamicMessage, name: &str, at: &str) -> Vec<Value> {
    match field(msg, name, at).into_owned() {
        Value::List(items) => items,
        other => panic!("{at}: field {name:?} is {other:?}, not a repeated field"),
    }
}

fn vec3_of(msg: &DynamicMessage, name: &str, at: &str) -> Vector3<f64> {
    let v = msg_of(msg, name, at);
    let at = format!("{at}.{name}");
    Vector3::new(
        f64_of(&v, "x", &at),
        f64_of(&v, "y", &at),
        f64_of(&v, "z", &at),
    )
}

/// Bitwise equality of a double the log holds with the one the run computed: the derive writes
/// every double as its 8 raw bytes, so even the sign of a zero and a NaN's payload survive.
fn same(what: &str, got: f64, want: f64) {
    assert!(
        got.to_bits() == want.to_bits(),
        "{what}: the log holds {got:e} ({:#018x}) but the run computed {want:e} ({:#018x}) \
         (difference {:e}); asserted bit for bit",
        got.to_bits(),
        want.to_bits(),
        got - want
    );
}

fn same3(what: &str, got: Vector3<f64>, want: Vector3<f64>) {
    for (k, c) in ["x", "y", "z"].iter().enumerate() {
        same(&format!("{what}.{c}"), got[k], want[k]);
    }
}

/// Exact equality (`==`, or both NaN) for the foxglove well-known messages: prost, which
/// encodes them, omits a zero double, so a −0.0 reads back as +0.0; any other value is exact.
fn same_value(what: &str, got: f64, want: f64) {
    assert!(
        got == want || (got.is_nan() && want.is_nan()),
        "{what}: the log holds {got:e} but the run computed {want:e} (difference {:e}); \
         asserted exactly",
        got - want
    );
}

fn same3_value(what: &str, got: Vector3<f64>, want: Vector3<f64>) {
    for (k, c) in ["x", "y", "z"].iter().enumerate() {
        same_value(&format!("{what}.{c}"), got[k], want[k]);
    }
}

fn iso_from_tf(t: &fm::FrameTransform) -> Isometry3<f64> {
    let p = t
        .translation
        .as_ref()
        .expect("transform without translation");
    let q = t.rotation.as_ref().expect("transform without rotation");
    let quat = Quaternion::new(q.w, q.x, q.y, q.z);
    assert!(
        (quat.norm() - 1.0).abs() < 1e-12,
        "frame {:?}: rotation quaternion is not unit (norm {})",
        t.child_frame_id,
        quat.norm()
    );
    Isometry3::from_parts(
        Translation3::new(p.x, p.y, p.z),
        UnitQuaternion::new_unchecked(quat),
    )
}

/// Largest difference between two poses (translation components and rotation-matrix entries).
fn pose_diff(a: &Isometry3<f64>, b: &Isometry3<f64>) -> f64 {
    let dt = (a.translation.vector - b.translation.vector).amax();
    let dr = (a.rotation.to_rotation_matrix().matrix() - b.rotation.to_rotation_matrix().matrix())
        .amax();
    dt.max(dr)
}

/// The paper's closed form by hand: (M12, F23) at t.
fn lagrange_by_hand(t: f64) -> (f64, f64) {
    let (m2, m3, g) = (0.39, 0.546, 9.81);
    let j_a = m2 * (0.25 + 1e-4) / 12.0 + m2 * 0.0625 + m3 * 2e-4 / 12.0 + m3 * 0.25;
    let phi2 = -0.4 * (PI * t / 2.0).cos().powi(2);
    let phi2_dd = 0.2 * PI * PI * (PI * t).cos();
    let m12 = j_a * phi2_dd - (m2 * g * 0.25 + m3 * g * 0.5 - 4.0 * 0.5) * phi2.sin()
        + (-3.0) * 0.5 * phi2.cos();
    let f23 = 0.546 * (-48.0 * t) + 2.0;
    (m12, f23)
}

// ---------------------------------------------------------------------------------------------
// 1. Summary and indexes.
// ---------------------------------------------------------------------------------------------

#[test]
fn summary_statistics_and_indexes() {
    let (path, bytes, log) = seed_file("summary", None);
    let s = summary(&bytes);
    let per_step = per_step_topics().len() as u64;
    let steps_logged = 501u64;
    // The display channels at 100 Hz: 51 instants.
    let expected_messages = per_step * steps_logged + 2 * 51 + 2;
    println!(
        "seed run log {path:?}: {} bytes, {} messages, {} chunks",
        bytes.len(),
        log.messages,
        s.chunk_indexes.len()
    );
    assert_eq!(
        log.messages, expected_messages,
        "LogSummary.messages: {per_step} per-step channels × 501 steps + 2 display channels × 51 + /robot + /robot_description"
    );
    assert!(log.warnings.is_empty(), "warnings: {:?}", log.warnings);

    // Statistics.
    let st = s
        .stats
        .as_ref()
        .expect("the summary has no statistics record");
    assert_eq!(
        st.message_count, expected_messages,
        "statistics.message_count"
    );
    assert_eq!(st.schema_count, 6, "statistics.schema_count (6 schemas)");
    assert_eq!(
        st.channel_count as usize,
        channel_table().len(),
        "statistics.channel_count"
    );
    assert_eq!(st.attachment_count, 1, "statistics.attachment_count");
    assert_eq!(st.metadata_count, 3, "statistics.metadata_count");
    assert_eq!(
        st.chunk_count as usize,
        s.chunk_indexes.len(),
        "statistics.chunk_count vs the chunk indexes"
    );
    assert!(st.chunk_count >= 1, "no chunks");
    assert_eq!(st.message_start_time, 0, "statistics.message_start_time");
    assert_eq!(
        st.message_end_time, 500_000_000,
        "statistics.message_end_time must be t = 0.5 s"
    );
    assert_eq!(
        st.channel_message_counts.values().sum::<u64>(),
        st.message_count,
        "per-channel counts do not add up"
    );
    assert_eq!(
        s.channels.len(),
        channel_table().len(),
        "channels in summary"
    );
    assert_eq!(s.schemas.len(), 6, "schemas in summary");

    // Chunk indexes: zstd, with message indexes that are usable.
    let streamed = messages(&bytes);
    assert_eq!(
        streamed.len() as u64,
        expected_messages,
        "messages streamed"
    );
    let mut from_chunks = Vec::new();
    let mut indexed: BTreeMap<u16, u64> = BTreeMap::new();
    for (k, ci) in s.chunk_indexes.iter().enumerate() {
        assert_eq!(
            ci.compression, "zstd",
            "chunk {k} is compressed with {:?}, not zstd",
            ci.compression
        );
        assert!(
            ci.compressed_size < ci.uncompressed_size,
            "chunk {k}: compressed {} >= uncompressed {}",
            ci.compressed_size,
            ci.uncompressed_size
        );
        assert!(
            !ci.message_index_offsets.is_empty(),
            "chunk {k} has no message indexes"
        );
        let idx = s
            .read_message_indexes(&bytes, ci)
            .unwrap_or_else(|e| panic!("chunk {k}: message indexes do not read: {e}"));
        let chunk_msgs: Vec<mcap::Message> = s
            .stream_chunk(&bytes, ci)
            .unwrap_or_else(|e| panic!("chunk {k} does not stream: {e}"))
            .map(|m| m.unwrap_or_else(|e| panic!("chunk {k}: a message does not read: {e}")))
            .collect();
        let entries: usize = idx.values().map(|v| v.len()).sum();
        assert_eq!(
            entries,
            chunk_msgs.len(),
            "chunk {k}: message index entries vs messages in the chunk"
        );
        for m in &chunk_msgs {
            assert!(
                m.log_time >= ci.message_start_time && m.log_time <= ci.message_end_time,
                "chunk {k}: a message at {} ns lies outside the chunk's time range",
                m.log_time
            );
        }
        for (ch, list) in &idx {
            *indexed.entry(ch.id).or_default() += list.len() as u64;
            // Seek to the first and last message of each channel by the index.
            for e in [list.first().unwrap(), list.last().unwrap()] {
                let m = s.seek_message(&bytes, ci, e).unwrap_or_else(|err| {
                    panic!(
                        "chunk {k}: seek to {} at {} ns fails: {err}",
                        ch.topic, e.log_time
                    )
                });
                assert_eq!(m.channel.id, ch.id, "seek landed on another channel");
                assert_eq!(m.log_time, e.log_time, "seek landed on another message");
            }
        }
        from_chunks.extend(chunk_msgs.into_iter().map(|m| (m.channel.id, m.log_time)));
    }
    let linear: Vec<(u16, u64)> = streamed
        .iter()
        .map(|m| (m.channel.id, m.log_time))
        .collect();
    assert_eq!(
        from_chunks, linear,
        "messages read chunk by chunk through the index differ from the linear read"
    );
    assert_eq!(
        indexed, st.channel_message_counts,
        "message index entries per channel vs statistics"
    );

    // Attachment: the URDF.
    assert_eq!(s.attachment_indexes.len(), 1, "attachment indexes");
    let ai = &s.attachment_indexes[0];
    assert_eq!(ai.name, "three_member.urdf", "attachment name");
    assert_eq!(ai.media_type, "application/xml", "attachment media type");
    assert_eq!(
        ai.data_size as usize,
        seed::URDF.len(),
        "attachment data size"
    );
    let att = mcap::read::attachment(&bytes, ai)
        .unwrap_or_else(|e| panic!("the attachment does not read through its index: {e}"));
    assert!(
        att.data.as_ref() == seed::URDF.as_bytes(),
        "the attached URDF differs from seed::URDF"
    );

    // Metadata.
    let mut meta = BTreeMap::new();
    for mi in &s.metadata_indexes {
        let m = mcap::read::metadata(&bytes, mi)
            .unwrap_or_else(|e| panic!("metadata {:?} does not read: {e}", mi.name));
        assert_eq!(m.name, mi.name, "metadata index name vs record name");
        meta.insert(m.name.clone(), m.metadata);
    }
    assert_eq!(
        meta.keys().map(|k| k.as_str()).collect::<Vec<_>>(),
        ["display", "kinetostat", "scenario"],
        "metadata records"
    );
    let sc = &meta["scenario"];
    let want = |k: &str, v: &str| {
        assert_eq!(
            sc.get(k).map(|s| s.as_str()),
            Some(v),
            "scenario metadata {k:?} (all: {sc:?})"
        )
    };
    want("dt", "0.0001");
    want("duration", "0.5");
    want("gravity", "0 0 -9.81");
    want("robot", "three_member");
    want("urdf", seed::URDF_NAME);
    want("log_stride_steps", "10");
    want(
        "joint.joint_a",
        &format!("motion q(t) = {}", seed::PHI2_LAW),
    );
    want("joint.joint_b", &format!("motion q(t) = {}", seed::S3_LAW));
    want(
        "load.1",
        "on link \"gripper_d\" at (0, 0, 0) in its frame: force (2, -3, 4) N, torque (0, 0, 0) N*m, world axes",
    );
    let prog = &meta["kinetostat"];
    assert_eq!(
        prog.get("version").map(|s| s.as_str()),
        Some(env!("CARGO_PKG_VERSION")),
        "kinetostat metadata version"
    );
    assert_eq!(
        prog.get("wrench_convention").map(|s| s.as_str()),
        Some(kinetostat::output::report::CONVENTION),
        "kinetostat metadata wrench_convention"
    );
    cleanup(&[&path]);
}

// ---------------------------------------------------------------------------------------------
// 2. Channels, schemas and the Foxglove layout.
// ---------------------------------------------------------------------------------------------

#[test]
fn channels_have_the_schemas_foxglove_needs() {
    let (path, bytes, _) = seed_file("channels", None);
    let s = summary(&bytes);
    let table = channel_table();
    let topics: BTreeSet<&str> = s.channels.values().map(|c| c.topic.as_str()).collect();
    let expected: BTreeSet<&str> = table.keys().map(|k| k.as_str()).collect();
    assert_eq!(
        topics, expected,
        "the file's topics differ from the module docs' channel table"
    );
    // The schema data each name must carry: foxglove's descriptors for the well-known types, the
    // derive's for the kinetostat structs.
    let own = |sch: Option<foxglove::Schema>| sch.expect("a protobuf type has a schema");
    let want_schemas: BTreeMap<&str, foxglove::Schema> = [
        (
            "foxglove.FrameTransforms",
            own(fm::FrameTransforms::get_schema()),
        ),
        ("foxglove.SceneUpdate", own(fm::SceneUpdate::get_schema())),
        (
            "jointstates.JointStates",
            own(km::JointStates::get_schema()),
        ),
        ("wrench.Wrench", own(km::Wrench::get_schema())),
        ("efforts.Efforts", own(km::Efforts::get_schema())),
        (
            "robotdescription.RobotDescription",
            own(km::RobotDescription::get_schema()),
        ),
    ]
    .into_iter()
    .collect();
    let shapes = kinetostat_shapes();
    for c in s.channels.values() {
        let (schema_name, schema_enc, msg_enc) = table[&c.topic];
        assert_eq!(c.message_encoding, msg_enc, "{}: message encoding", c.topic);
        let sch = c
            .schema
            .as_ref()
            .unwrap_or_else(|| panic!("{}: channel has no schema", c.topic));
        assert_eq!(sch.name, schema_name, "{}: schema name", c.topic);
        assert_eq!(sch.encoding, schema_enc, "{}: schema encoding", c.topic);
        let want = &want_schemas[schema_name];
        assert_eq!(want.name, schema_name, "the type's own schema name");
        assert_eq!(want.encoding, "protobuf", "the type's own schema encoding");
        assert!(
            sch.data.as_ref() == want.data.as_ref(),
            "{}: schema data is not the {schema_name} descriptor set",
            c.topic
        );
        // The descriptor set loads on its own and defines the message, in the shape the
        // kinetostat structs promise.
        let desc = descriptor(sch);
        assert_eq!(desc.full_name(), schema_name, "{}: message name", c.topic);
        if let Some(want_shape) = shapes.get(schema_name) {
            assert_eq!(
                shape(&desc),
                *want_shape,
                "{}: the {schema_name} descriptor's fields",
                c.topic
            );
        }
    }
    // Every kinetostat schema is in the seed run's file, once.
    let names: Vec<&str> = s.schemas.values().map(|x| x.name.as_str()).collect();
    for name in shapes.keys() {
        assert_eq!(
            names.iter().filter(|n| *n == name).count(),
            1,
            "schema {name} in the summary (all: {names:?})"
        );
    }
    cleanup(&[&path]);
}

/// (where in the layout, path) pairs.
type Paths = Vec<(String, String)>;

/// The layout's plot paths and 3D topics: (where in the layout, path).
fn layout_paths(layout: &serde_json::Value) -> (Paths, Paths) {
    fn walk(
        v: &serde_json::Value,
        at: &str,
        paths: &mut Vec<(String, String)>,
        topics: &mut Vec<(String, String)>,
    ) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    let here = format!("{at}/{k}");
                    if k == "paths" {
                        let list = x
                            .as_array()
                            .unwrap_or_else(|| panic!("layout {here}: not an array"));
                        for (i, p) in list.iter().enumerate() {
                            let value = p["value"].as_str().unwrap_or_else(|| {
                                panic!("layout {here}[{i}]: no string \"value\": {p}")
                            });
                            paths.push((format!("{here}[{i}]"), value.to_string()));
                        }
                    } else if k == "topics" && at.starts_with("/configById/3D!") {
                        let m = x
                            .as_object()
                            .unwrap_or_else(|| panic!("layout {here}: not an object"));
                        for t in m.keys() {
                            topics.push((here.clone(), t.clone()));
                        }
                    } else {
                        walk(x, &here, paths, topics);
                    }
                }
            }
            serde_json::Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    walk(x, &format!("{at}[{i}]"), paths, topics);
                }
            }
            _ => {}
        }
    }
    let (mut paths, mut topics) = (Vec::new(), Vec::new());
    walk(layout, "", &mut paths, &mut topics);
    (paths, topics)
}

/// Splits a Foxglove message path `/topic.field.field` at the longest topic of the file it
/// starts with; the segments are plain field names, or a repeated field with an index
/// (`joints[3]`); no slices, filters or variables.
fn split_message_path<'p>(path: &'p str, topics: &BTreeSet<&str>) -> (&'p str, Vec<&'p str>) {
    // A quoted topic (`"/wrench/arm.joint".actuation`): the text between the quotes.
    if let Some(rest) = path.strip_prefix('"') {
        let end = rest.find('"').expect("a closing quote");
        let topic = &rest[..end];
        assert!(
            topics.contains(topic),
            "layout path {path:?}: topic {topic:?} is not in the log"
        );
        let fields: Vec<&str> = rest[end + 2..].split('.').collect();
        return (topic, fields);
    }
    let topic = topics
        .iter()
        .filter(|t| {
            path.len() > t.len() && path.starts_with(**t) && path[t.len()..].starts_with('.')
        })
        .max_by_key(|t| t.len())
        .unwrap_or_else(|| panic!("layout path {path:?}: no topic of the log followed by '.'"));
    let fields: Vec<&str> = path[topic.len() + 1..].split('.').collect();
    for f in &fields {
        let (name, index) = segment(f);
        assert!(
            !name.is_empty()
                && name.chars().next().unwrap().is_ascii_alphabetic()
                && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
                && (index.is_some() || !f.contains('[')),
            "layout path {path:?}: segment {f:?} is not a field name or an indexed one (this \
             test resolves only those)"
        );
    }
    (&path[..topic.len()], fields)
}

/// A path segment: the field name and, for `name[k]`, the index.
fn segment(f: &str) -> (&str, Option<usize>) {
    match f.split_once('[') {
        Some((name, rest)) => (name, rest.strip_suffix(']').and_then(|k| k.parse().ok())),
        None => (f, None),
    }
}

fn is_numeric(k: &Kind) -> bool {
    matches!(
        k,
        Kind::Double
            | Kind::Float
            | Kind::Int32
            | Kind::Int64
            | Kind::Uint32
            | Kind::Uint64
            | Kind::Sint32
            | Kind::Sint64
            | Kind::Fixed32
            | Kind::Fixed64
            | Kind::Sfixed32
            | Kind::Sfixed64
    )
}

/// Checks a layout against a run file: every 3-D topic is in the file, and every plot path
/// resolves in its channel's schema to a single number that every message of the topic has.
fn check_layout(layout: &serde_json::Value, bytes: &[u8], what: &str) {
    let (paths, panel_topics) = layout_paths(layout);
    assert!(!paths.is_empty(), "{what}: the layout has no plot paths");
    assert!(
        !panel_topics.is_empty(),
        "{what}: the layout's 3D panel shows no topics"
    );
    let s = summary(bytes);
    let descs = descriptors(&s);
    let channel_desc: BTreeMap<&str, &MessageDescriptor> = s
        .channels
        .values()
        .map(|c| (c.topic.as_str(), &descs[&c.schema.as_ref().unwrap().id]))
        .collect();
    let topics: BTreeSet<&str> = channel_desc.keys().copied().collect();
    for (at, t) in &panel_topics {
        assert!(
            topics.contains(t.as_str()),
            "{what}: layout {at}: topic {t:?} is not in the log (topics: {topics:?})"
        );
    }
    let msgs = messages(bytes);
    let by = by_topic(&msgs);
    let mut kinetostat_schemas = BTreeSet::new();
    let mut values_read = 0usize;
    for (at, p) in &paths {
        let (topic, fields) = split_message_path(p, &topics);
        // The field path resolves in the channel's descriptor, to a singular number.
        let mut desc = channel_desc[topic].clone();
        if kinetostat_shapes().contains_key(desc.full_name()) {
            kinetostat_schemas.insert(desc.full_name().to_string());
        }
        for (i, f) in fields.iter().enumerate() {
            let (name, index) = segment(f);
            let fd = desc.get_field_by_name(name).unwrap_or_else(|| {
                panic!(
                    "{what}: layout {at}: {p:?}: {} has no field {name:?} (it has {:?})",
                    desc.full_name(),
                    desc.fields()
                        .map(|x| x.name().to_string())
                        .collect::<Vec<_>>()
                )
            });
            assert_eq!(
                fd.is_list(),
                index.is_some(),
                "{what}: layout {at}: {p:?}: {f:?}: a repeated field needs an index, a single one none"
            );
            assert!(!fd.is_map(), "{what}: layout {at}: {p:?}: {f:?} is a map");
            if i + 1 < fields.len() {
                match fd.kind() {
                    Kind::Message(m) => desc = m,
                    k => panic!("{what}: layout {at}: {p:?}: {f:?} is {k:?}, not a message"),
                }
            } else {
                assert!(
                    is_numeric(&fd.kind()) && index.is_none(),
                    "{what}: layout {at}: {p:?}: {f:?} is {:?}, not a number to plot",
                    fd.kind()
                );
            }
        }
        // And in every message of that topic it reads as a finite double.
        let list = &by[topic];
        assert!(
            !list.is_empty(),
            "{what}: layout {at}: {topic} has no messages"
        );
        for m in list {
            let mat = format!("{what}: layout {at}: {p:?} at {} ns", m.log_time);
            let mut msg = decode_pb(channel_desc[topic], &m.data, &mat);
            for f in &fields[..fields.len() - 1] {
                msg = match segment(f) {
                    (name, Some(k)) => {
                        let list = list_of(&msg, name, &mat);
                        let item = list
                            .get(k)
                            .unwrap_or_else(|| panic!("{mat}: {name} has {} items", list.len()));
                        item.as_message()
                            .unwrap_or_else(|| panic!("{mat}: {name}[{k}] is not a message"))
                            .clone()
                    }
                    (name, None) => msg_of(&msg, name, &mat),
                };
            }
            let x = f64_of(&msg, fields[fields.len() - 1], &mat);
            assert!(x.is_finite(), "{mat}: {x}");
            values_read += 1;
        }
    }
    println!(
        "{what}: {} plot paths over the kinetostat schemas {kinetostat_schemas:?} resolve; \
         {values_read} values read; 3D topics {:?}",
        paths.len(),
        panel_topics.iter().map(|x| &x.1).collect::<Vec<_>>()
    );
}

/// The shipped seed layout against the seed run's file.
#[test]
fn the_foxglove_layout_plots_fields_the_log_has() {
    let layout_file = Path::new(env!("CARGO_MANIFEST_DIR")).join("foxglove/kinetostat-layout.json");
    let text = std::fs::read_to_string(&layout_file)
        .unwrap_or_else(|e| panic!("cannot read {layout_file:?}: {e}"));
    let layout: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{layout_file:?} is not JSON: {e}"));
    let (path, bytes, _) = seed_file("layout", None);
    check_layout(&layout, &bytes, "foxglove/kinetostat-layout.json");
    cleanup(&[&path]);
}

/// A golden doc-sync check: the seed's shipped layout (foxglove/kinetostat-layout.json) is the
/// one the code builds for the built-in run. It shows that the shipped file matches the
/// program, not that the layout is right (that is `check_layout`'s work in the tests around
/// it). `KINETOSTAT_BLESS=1` rewrites the file; it is refused under CI
/// (`crate::common::bless`).
#[test]
fn the_shipped_seed_layout_is_the_generated_one() {
    let f = seed::scenario_file().expect("the built-in scenario reads");
    let spec = kinetostat::output::layout::LayoutSpec {
        model: &f.model,
        scenario: &f.scenario,
        bounds: kinetostat::output::layout::SceneBounds::of_run(&f.model, &f.scenario),
        analytic: true,
        lagrange: true,
        motion: false,
        reaction_joint: kinetostat::output::layout::default_reaction_joint(&f.model),
    };
    let want =
        serde_json::to_string_pretty(&kinetostat::output::layout::layout(&spec)).unwrap() + "\n";
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("foxglove/kinetostat-layout.json");
    let got = std::fs::read_to_string(&file).unwrap_or_default();
    if got != want {
        if crate::common::bless::blessing("foxglove/kinetostat-layout.json") {
            std::fs::write(&file, want).unwrap();
            return;
        }
        panic!(
            "foxglove/kinetostat-layout.json is not the generated seed layout; it should be:\n{want}"
        );
    }
}

/// Every run writes a layout built for its robot beside its file: for the seed, the UR5 and the
/// branching tree arm, every path of it resolves in the file, every panel has a title, and the
/// 3-D panel shows exactly the file's scene and transform topics.
#[test]
fn every_run_writes_a_layout_for_its_robot() {
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let cases: Vec<(&str, Model, Scenario)> = {
        let (m, s) = seed_case(1e-3, 0.5);
        let mut v = vec![("seed", m, s)];
        for name in ["ur5.toml", "tree_arm.toml"] {
            let f = kinetostat::run::scenario_file::ScenarioFile::read(&robots.join(name))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            let mut sc = f.scenario;
            sc.duration = 0.1;
            v.push((name, f.model, sc));
        }
        v
    };
    for (name, model, sc) in cases {
        let path = tmp_path(&format!("layout-{name}"));
        run_logged(&model, &sc, &path, Some(100.0), None)
            .unwrap_or_else(|e| panic!("{name}: the run failed: {e}"));
        let layout_file = kinetostat::output::layout::layout_path(&path);
        let text = std::fs::read_to_string(&layout_file)
            .unwrap_or_else(|e| panic!("{name}: no layout {layout_file:?}: {e}"));
        let layout: serde_json::Value = serde_json::from_str(&text).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        check_layout(&layout, &bytes, name);
        // Every panel has a title.
        let panels = layout["configById"].as_object().expect("configById");
        for (id, cfg) in panels {
            let title = cfg["foxglovePanelTitle"].as_str().unwrap_or("");
            assert!(
                !title.is_empty(),
                "{name}: panel {id} has no foxglovePanelTitle"
            );
        }
        // Every moving joint has its effort plot, with the reference.
        for j in model.joints.iter().filter(|j| j.kind.ndofs() > 0) {
            let wanted = format!("/wrench/{}.actuation", j.name);
            assert!(
                text.contains(&format!("\"{wanted}\"")),
                "{name}: no plot of {wanted}"
            );
        }
        // The 3-D panel's topics: the file's SceneUpdate and FrameTransforms topics.
        let s = summary(&bytes);
        let mut scene_topics: Vec<&str> = s
            .channels
            .values()
            .filter(|c| {
                matches!(
                    c.schema.as_ref().map(|x| x.name.as_str()),
                    Some("foxglove.SceneUpdate" | "foxglove.FrameTransforms")
                )
            })
            .map(|c| c.topic.as_str())
            .collect();
        scene_topics.sort();
        let mut shown: Vec<&str> = layout["configById"]["3D!kinetostat"]["topics"]
            .as_object()
            .expect("the 3-D panel's topics")
            .keys()
            .map(|k| k.as_str())
            .collect();
        shown.sort();
        assert_eq!(shown, scene_topics, "{name}: the 3-D panel's topics");
        cleanup(&[&path]);
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Every message decodes; counts follow the logging rate.
// ---------------------------------------------------------------------------------------------

/// Decodes every message with its channel's schema (prost-reflect on the file's descriptor
/// set; `foxglove::Decode` as well for the well-known types); returns topic -> log times.
fn decode_all(bytes: &[u8]) -> BTreeMap<String, Vec<u64>> {
    let s = summary(bytes);
    let descs = descriptors(&s);
    let mut times: BTreeMap<String, Vec<u64>> = BTreeMap::new();
    for c in s.channels.values() {
        times.insert(c.topic.clone(), Vec::new());
    }
    let mut last_seq = None;
    for m in messages(bytes) {
        let topic = &m.channel.topic;
        let sch = m.channel.schema.as_ref().expect("schema");
        let at = format!("{topic} at {} ns", m.log_time);
        assert_eq!(m.log_time, m.publish_time, "{at}: publish time != log time");
        if let Some(prev) = last_seq {
            assert!(
                m.sequence > prev,
                "{at}: sequence {} after {prev}",
                m.sequence
            );
        }
        last_seq = Some(m.sequence);
        assert_eq!(
            (sch.encoding.as_str(), m.channel.message_encoding.as_str()),
            ("protobuf", "protobuf"),
            "{at}: schema / message encoding"
        );
        let msg = decode_pb(&descs[&sch.id], &m.data, &at);
        match sch.name.as_str() {
            "foxglove.FrameTransforms" => {
                let tf = fm::FrameTransforms::decode(&m.data[..])
                    .unwrap_or_else(|e| panic!("{at}: FrameTransforms does not decode: {e}"));
                assert!(!tf.transforms.is_empty(), "{at}: no transforms");
                assert_eq!(
                    list_of(&msg, "transforms", &at).len(),
                    tf.transforms.len(),
                    "{at}: transforms by the file's schema vs foxglove::Decode"
                );
            }
            "foxglove.SceneUpdate" => {
                let su = fm::SceneUpdate::decode(&m.data[..])
                    .unwrap_or_else(|e| panic!("{at}: SceneUpdate does not decode: {e}"));
                assert!(!su.entities.is_empty(), "{at}: no entities");
                assert_eq!(
                    list_of(&msg, "entities", &at).len(),
                    su.entities.len(),
                    "{at}: entities by the file's schema vs foxglove::Decode"
                );
            }
            "jointstates.JointStates" => {
                all_submessages_present(&msg, &at);
                let joints = list_of(&msg, "joints", &at);
                assert_eq!(joints.len(), JOINTS.len(), "{at}: joints");
                for (i, j) in joints.iter().enumerate() {
                    let j = j.as_message().expect("a joint is a message");
                    assert!(
                        !str_of(j, "name", &at).is_empty(),
                        "{at}: joint #{i} has no name"
                    );
                }
            }
            "wrench.Wrench" | "efforts.Efforts" => all_submessages_present(&msg, &at),
            "robotdescription.RobotDescription" => {
                assert!(
                    !str_of(&msg, "data", &at).is_empty(),
                    "{at}: empty robot description"
                );
            }
            name => panic!("{at}: unexpected schema {name}"),
        }
        times.get_mut(topic).unwrap().push(m.log_time);
    }
    times
}

fn check_counts(
    times: &BTreeMap<String, Vec<u64>>,
    expect_ns: &[u64],
    display_ns: &[u64],
    what: &str,
) {
    for topic in DISPLAY_TOPICS {
        assert_eq!(
            times[topic].as_slice(),
            display_ns,
            "{what}: {topic} log times (the display rate)"
        );
    }
    for topic in per_step_topics() {
        let t = &times[&topic];
        assert_eq!(
            t.len(),
            expect_ns.len(),
            "{what}: {topic} has {} messages, expected {}",
            t.len(),
            expect_ns.len()
        );
        assert_eq!(t.as_slice(), expect_ns, "{what}: {topic} log times");
    }
    for once in ["/robot", "/robot_description"] {
        assert_eq!(
            times[once],
            [0],
            "{what}: {once} must be written exactly once, at t = 0"
        );
    }
}

#[test]
fn every_message_decodes_and_counts_follow_the_rate() {
    // Default: every 10th step of dt = 1e-4 (1 kHz).
    let (p1, bytes, _) = seed_file("counts-default", None);
    let times = decode_all(&bytes);
    let want: Vec<u64> = (0..=500u64).map(|k| k * 1_000_000).collect();
    // The display channels at 100 Hz: every 100th step.
    let display: Vec<u64> = (0..=50u64).map(|k| k * 10_000_000).collect();
    check_counts(&times, &want, &display, "default rate");
    println!(
        "default: {} per step channel, {} bytes; every message decodes with its channel's schema",
        times["/tf"].len(),
        bytes.len()
    );

    // 100 Hz: every 100th step.
    let (p2, bytes, log) = seed_file("counts-100hz", Some(100.0));
    let times = decode_all(&bytes);
    let want: Vec<u64> = (0..=50u64).map(|k| k * 10_000_000).collect();
    check_counts(&times, &want, &want, "100 Hz");
    assert_eq!(log.messages, 51 * 18 + 2, "100 Hz: LogSummary.messages");
    println!(
        "100 Hz: {} per step channel, {} bytes",
        times["/tf"].len(),
        bytes.len()
    );

    // 300 Hz: stride round(33.3) = 33 steps, and the last step (t = 0.5 s) on top.
    let (p3, bytes, _) = seed_file("counts-300hz", Some(300.0));
    let times = decode_all(&bytes);
    let mut want: Vec<u64> = (0..=151u64).map(|k| ns(k as f64 * 33.0 * 1e-4)).collect();
    want.push(500_000_000);
    // Display: 100 steps is 3.03 log strides, so every 3 · 33 = 99 steps, and the last.
    let display = display_times(1e-4, 5000, 99, true);
    assert_eq!(display.len(), 52);
    check_counts(&times, &want, &display, "300 Hz");
    println!("300 Hz: {} per step channel", times["/tf"].len());

    // Every step at dt = 3e-4: n·dt·1e9 falls just below a whole number of ns at many steps
    // (n = 5, 9, 10, ...), so this pins the rounding (truncating would give 1 ns less).
    let dt = 3e-4;
    let (model, sc) = seed_case(dt, 0.03);
    let p4 = tmp_path("counts-every-step-3e-4");
    run_logged(&model, &sc, &p4, Some(1e4), None).expect("logged run at dt = 3e-4");
    let bytes = std::fs::read(&p4).unwrap();
    let times = decode_all(&bytes);
    let want: Vec<u64> = (0..=100u64).map(|n| ns(n as f64 * dt)).collect();
    let truncated = (0..=100u64)
        .filter(|n| (*n as f64 * dt * 1e9) as u64 != ns(*n as f64 * dt))
        .count();
    assert!(
        truncated > 0,
        "this case must have instants where rounding matters"
    );
    // Display: 100 Hz at dt = 3e-4 is every round(33.3) = 33 steps, and the last (100).
    let display = display_times(dt, 100, 33, true);
    assert_eq!(display.len(), 5);
    check_counts(&times, &want, &display, "dt = 3e-4, every step");
    for m in messages(&bytes).iter().filter(|m| m.channel.topic == "/tf") {
        let tf = fm::FrameTransforms::decode(&m.data[..]).unwrap();
        for t in &tf.transforms {
            let ts = t.timestamp.unwrap();
            assert_eq!(
                ts.sec() as u64 * 1_000_000_000 + ts.nsec() as u64,
                m.log_time,
                "/tf at {} ns: the transform's stamp differs from the log time",
                m.log_time
            );
        }
    }
    cleanup(&[&p1, &p2, &p3, &p4]);
}

/// A number the file states in its `display` metadata.
fn display_value(bytes: &[u8], key: &str) -> f64 {
    let s = summary(bytes);
    let mi = s
        .metadata_indexes
        .iter()
        .find(|m| m.name == "display")
        .expect("a display metadata record");
    let m = mcap::read::metadata(bytes, mi).expect("the display metadata reads");
    m.metadata[key].parse().expect("a number")
}

/// The arrow scale (m/N) the file states in its `display` metadata.
fn arrow_scale(bytes: &[u8]) -> f64 {
    display_value(bytes, "arrow_scale_m_per_N")
}

// ---------------------------------------------------------------------------------------------
// 4. Values equal the in-memory run.
// ---------------------------------------------------------------------------------------------

#[test]
fn values_equal_the_in_memory_run() {
    let (model, sc) = seed_case(1e-4, 0.5);
    let path = tmp_path("values");
    run_logged(&model, &sc, &path, None, None).expect("logged run");
    let bytes = std::fs::read(&path).unwrap();
    let mem = in_memory(&model, &sc);
    let reference = SeedReference::for_run(&model, &sc).expect("the seed run has a reference");
    let [iw, ia, ib, id] = reference.arm.joints;
    assert_eq!(
        [iw, ia, ib, id].map(|j| model.joints[j].name.as_str()),
        JOINTS,
        "reference joints"
    );
    let descs = descriptors(&summary(&bytes));
    let msgs = messages(&bytes);
    let topics = by_topic(&msgs);
    let m_per_n = arrow_scale(&bytes);
    // The stated reference force is the larger of the robot's weight and its load: here the
    // weight, Σ m · 9.81 (independent of the layout code: the URDF's masses).
    let weight: f64 = model.links.iter().map(|l| l.mass).sum::<f64>() * 9.81;
    assert!(weight > (2.0f64 * 2.0 + 9.0 + 16.0).sqrt());
    let stated = display_value(&bytes, "arrow_reference_force_N");
    assert!(
        (stated - weight).abs() <= 1e-12 * weight,
        "reference force {stated} N, the robot's weight {weight} N"
    );
    let mut checked = 0usize;
    let mut lagrange_max = (0.0f64, 0.0f64);
    for (k, m) in msgs.iter().enumerate() {
        let topic = m.channel.topic.as_str();
        if topic == "/robot" || topic == "/robot_description" {
            continue;
        }
        let r = mem.get(&m.log_time).unwrap_or_else(|| {
            panic!(
                "{topic}: message #{k} at {} ns is at no instant of the run",
                m.log_time
            )
        });
        assert_eq!(
            ns(r.step as f64 * 1e-4),
            m.log_time,
            "log time of step {}",
            r.step
        );
        let at = format!("{topic} at t = {} s (step {})", r.time, r.step);
        let a = reference.at(r.time).unwrap();
        if topic == "/tf" {
            let tf = fm::FrameTransforms::decode(&m.data[..]).unwrap();
            let names: Vec<&str> = tf
                .transforms
                .iter()
                .map(|t| t.child_frame_id.as_str())
                .collect();
            let links: Vec<&str> = model.links[1..].iter().map(|l| l.name.as_str()).collect();
            assert_eq!(names, links, "{at}: frames (every link but the world root)");
            for t in &tf.transforms {
                let i = model.link_index(&t.child_frame_id).unwrap();
                assert_eq!(t.parent_frame_id, "world", "{at}: parent frame");
                let ts = t.timestamp.expect("a transform without timestamp");
                assert_eq!(
                    ts.sec() as u64 * 1_000_000_000 + ts.nsec() as u64,
                    m.log_time,
                    "{at}: transform timestamp"
                );
                let p = &r.link_poses[i];
                let tr = t.translation.as_ref().unwrap();
                let q = t.rotation.as_ref().unwrap();
                let what = format!("{at}: {}", t.child_frame_id);
                same3_value(
                    &format!("{what} translation"),
                    Vector3::new(tr.x, tr.y, tr.z),
                    p.translation.vector,
                );
                same_value(&format!("{what} rotation.x"), q.x, p.rotation.i);
                same_value(&format!("{what} rotation.y"), q.y, p.rotation.j);
                same_value(&format!("{what} rotation.z"), q.z, p.rotation.k);
                same_value(&format!("{what} rotation.w"), q.w, p.rotation.w);
            }
        } else if topic == "/loads" || topic == "/labels" {
            // One entity per link that carries arrows (the load's link and every joint's
            // child), in link order, in that link's frame and locked to it; in each, the
            // link's loads first, then the reaction force of the joint whose child it is.
            let su = fm::SceneUpdate::decode(&m.data[..]).unwrap();
            let kind = &topic[1..];
            let mut links: Vec<usize> = model.joints.iter().map(|j| j.child).collect();
            links.extend(r.loads.iter().map(|l| l.link));
            links.sort_unstable();
            links.dedup();
            let names: Vec<&str> = su.entities.iter().map(|e| e.frame_id.as_str()).collect();
            let want: Vec<&str> = links
                .iter()
                .map(|&l| model.links[l].name.as_str())
                .collect();
            assert_eq!(names, want, "{at}: one entity per link carrying arrows");
            for (e, &l) in su.entities.iter().zip(&links) {
                assert!(e.frame_locked, "{at}: entity {} must follow its link", e.id);
                assert_eq!(
                    e.id,
                    format!("{kind}/{}", model.links[l].name),
                    "{at}: entity id"
                );
                let ts = e.timestamp.expect("an entity without timestamp");
                assert_eq!(
                    ts.sec() as u64 * 1_000_000_000 + ts.nsec() as u64,
                    m.log_time,
                    "{at}: entity timestamp"
                );
                // What this link should carry: (world point, world force, label).
                let mut expect: Vec<(Vector3<f64>, Vector3<f64>, String)> = Vec::new();
                for (k, ld) in r.loads.iter().enumerate().filter(|(_, ld)| ld.link == l) {
                    expect.push((
                        ld.point,
                        ld.force,
                        format!(
                            "load {} on {} {:.2} N",
                            k + 1,
                            model.links[l].name,
                            ld.force.norm()
                        ),
                    ));
                }
                for (j, w) in r.wrenches.iter().enumerate() {
                    if model.joints[j].child == l && w.force_world.norm() >= 1e-12 {
                        expect.push((
                            r.link_poses[l].translation.vector,
                            w.force_world,
                            format!(
                                "{} reaction on {} {:.2} N",
                                model.joints[j].name,
                                model.links[l].name,
                                w.force_world.norm()
                            ),
                        ));
                    }
                }
                let pose = &r.link_poses[l];
                let what = format!("{at}: {}", e.id);
                if kind == "labels" {
                    let texts: Vec<&str> = e.texts.iter().map(|t| t.text.as_str()).collect();
                    let want: Vec<&str> = expect.iter().map(|x| x.2.as_str()).collect();
                    assert_eq!(texts, want, "{what}: labels");
                    continue;
                }
                assert_eq!(e.arrows.len(), expect.len(), "{what}: arrows");
                for (ar, (p, f, name)) in e.arrows.iter().zip(&expect) {
                    let ap = ar.pose.as_ref().unwrap();
                    let pos = ap.position.as_ref().unwrap();
                    // The arrow's origin and direction, taken to world axes by the link pose.
                    let origin = pose * nalgebra::Point3::new(pos.x, pos.y, pos.z);
                    same3_value(&format!("{what}: {name} arrow origin"), origin.coords, *p);
                    let len = ar.shaft_length + ar.head_length;
                    assert!(
                        (len - f.norm() * m_per_n).abs() < 1e-12,
                        "{what}: {name} arrow length {len} for |F| = {}",
                        f.norm()
                    );
                    let o = ap.orientation.as_ref().unwrap();
                    let local = UnitQuaternion::new_normalize(Quaternion::new(o.w, o.x, o.y, o.z));
                    let dir = pose.rotation * local * Vector3::x();
                    assert!(
                        (dir - f.normalize()).amax() < 1e-12,
                        "{what}: {name} arrow points along {dir:?}, not along its force"
                    );
                }
            }
        } else if topic == "/joint_states" {
            let v = decode_pb(&descs[&m.channel.schema.as_ref().unwrap().id], &m.data, &at);
            let joints = list_of(&v, "joints", &at);
            let names: Vec<String> = joints
                .iter()
                .map(|x| str_of(x.as_message().unwrap(), "name", &at))
                .collect();
            let want: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
            assert_eq!(names, want, "{at}: joints, in model order");
            assert_eq!(want, JOINTS, "the seed model's joints");
            for (j, joint) in model.joints.iter().enumerate() {
                let s = joints[j].as_message().unwrap();
                let st = &r.joints[j];
                let what = format!("{at}: {}", joint.name);
                same(
                    &format!("{what}.position"),
                    f64_of(s, "position", &what),
                    st.position,
                );
                same(
                    &format!("{what}.velocity"),
                    f64_of(s, "velocity", &what),
                    st.velocity,
                );
                same(
                    &format!("{what}.acceleration"),
                    f64_of(s, "acceleration", &what),
                    st.acceleration,
                );
                same(
                    &format!("{what}.effort"),
                    f64_of(s, "effort", &what),
                    r.wrenches[j].actuation,
                );
            }
        } else if topic == "/analytic/lagrange" || topic == "/error/lagrange" {
            let v = decode_pb(&descs[&m.channel.schema.as_ref().unwrap().id], &m.data, &at);
            let (gm, gf) = (f64_of(&v, "m12", &at), f64_of(&v, "f23", &at));
            if topic == "/analytic/lagrange" {
                same(&format!("{at}: M12 vs analytic module"), gm, a.m12);
                same(&format!("{at}: F23 vs analytic module"), gf, a.f23);
                let (hm, hf) = lagrange_by_hand(r.time);
                lagrange_max.0 = lagrange_max.0.max((gm - hm).abs());
                lagrange_max.1 = lagrange_max.1.max((gf - hf).abs());
                assert!(
                    (gm - hm).abs() <= 1e-12,
                    "{at}: M12 = {gm} but the paper's closed form gives {hm} (diff {:e})",
                    gm - hm
                );
                assert!(
                    (gf - hf).abs() <= 1e-12,
                    "{at}: F23 = {gf} but the paper's closed form gives {hf} (diff {:e})",
                    gf - hf
                );
            } else {
                same(
                    &format!("{at}: M12 error"),
                    gm,
                    r.wrenches[ia].actuation - a.m12,
                );
                same(
                    &format!("{at}: F23 error"),
                    gf,
                    r.wrenches[ib].actuation - a.f23,
                );
            }
        } else {
            // /wrench/<j>, /analytic/<j>, /error/<j>
            let (kind, name) = topic[1..].split_once('/').unwrap();
            let j = model.joint_index(name).unwrap();
            let slot = reference.arm.joints.iter().position(|x| *x == j);
            let s = r.wrenches[j];
            let w = match kind {
                "wrench" => s,
                "analytic" => a.wrenches[slot.unwrap()],
                "error" => {
                    let e = a.wrenches[slot.unwrap()];
                    kinetostat::dynamics::wrench::JointWrench {
                        force: s.force - e.force,
                        torque: s.torque - e.torque,
                        force_world: s.force_world - e.force_world,
                        torque_world: s.torque_world - e.torque_world,
                        actuation: s.actuation - e.actuation,
                        limit: s.limit - e.limit,
                    }
                }
                _ => panic!("unexpected topic {topic}"),
            };
            let v = decode_pb(&descs[&m.channel.schema.as_ref().unwrap().id], &m.data, &at);
            let joint = &model.joints[j];
            let (cf, ct) = w.constraint(joint.kind, &joint.axis);
            same(
                &format!("{at}: actuation"),
                f64_of(&v, "actuation", &at),
                w.actuation,
            );
            same3(&format!("{at}: force"), vec3_of(&v, "force", &at), w.force);
            same3(
                &format!("{at}: torque"),
                vec3_of(&v, "torque", &at),
                w.torque,
            );
            same3(
                &format!("{at}: force_world"),
                vec3_of(&v, "force_world", &at),
                w.force_world,
            );
            same3(
                &format!("{at}: torque_world"),
                vec3_of(&v, "torque_world", &at),
                w.torque_world,
            );
            same3(
                &format!("{at}: constraint_force"),
                vec3_of(&v, "constraint_force", &at),
                cf,
            );
            same3(
                &format!("{at}: constraint_torque"),
                vec3_of(&v, "constraint_torque", &at),
                ct,
            );
        }
        checked += 1;
    }
    assert_eq!(
        checked,
        501 * 16 + 51 * 2,
        "messages checked: 16 per logged instant, 2 display channels at 100 Hz"
    );

    // The once-only channels.
    let desc = topics["/robot_description"][0];
    let v = decode_pb(
        &descs[&desc.channel.schema.as_ref().unwrap().id],
        &desc.data,
        "/robot_description",
    );
    assert!(
        str_of(&v, "data", "/robot_description") == seed::URDF,
        "/robot_description data is not the URDF text"
    );
    let robot = fm::SceneUpdate::decode(&topics["/robot"][0].data[..]).unwrap();
    let ids: Vec<&str> = robot.entities.iter().map(|e| e.id.as_str()).collect();
    let want: Vec<String> = model
        .links
        .iter()
        .map(|l| format!("link/{}", l.name))
        .collect();
    assert_eq!(ids, want, "/robot: one entity per link");
    for (e, l) in robot.entities.iter().zip(&model.links) {
        assert_eq!(e.frame_id, l.name, "/robot: entity frame");
        assert!(
            e.frame_locked,
            "/robot: entity {} must be frame-locked",
            e.id
        );
        assert!(
            e.lifetime.is_none_or(|d| d.sec() == 0 && d.nsec() == 0),
            "/robot: entity {} must be kept forever (zero lifetime), has {:?}",
            e.id,
            e.lifetime
        );
        assert_eq!(
            e.cubes.len(),
            l.visuals.len(),
            "/robot: link {} boxes",
            l.name
        );
    }
    println!(
        "values: {checked} per-step messages equal the in-memory run exactly (kinetostat \
         doubles bit for bit); \
         largest |M12 - hand|, |F23 - hand| = {:e}, {:e}",
        lagrange_max.0, lagrange_max.1
    );
    cleanup(&[&path]);
}

// ---------------------------------------------------------------------------------------------
// 5. The transform tree reproduces rapier's poses and the model's forward kinematics.
// ---------------------------------------------------------------------------------------------

#[test]
fn frame_transforms_reproduce_the_kinematics() {
    let (model, sc) = seed_case(1e-4, 0.5);
    let path = tmp_path("tf-chain");
    run_logged(&model, &sc, &path, None, None).expect("logged run");
    let bytes = std::fs::read(&path).unwrap();
    let mem = in_memory(&model, &sc);
    let mut worst = (0.0f64, 0.0f64, 0.0f64);
    let mut n = 0;
    for m in messages(&bytes)
        .into_iter()
        .filter(|m| m.channel.topic == "/tf")
    {
        let r = &mem[&m.log_time];
        let tf = fm::FrameTransforms::decode(&m.data[..]).unwrap();
        // child -> (parent, parent-to-child)
        let edges: BTreeMap<&str, (&str, Isometry3<f64>)> = tf
            .transforms
            .iter()
            .map(|t| {
                (
                    t.child_frame_id.as_str(),
                    (t.parent_frame_id.as_str(), iso_from_tf(t)),
                )
            })
            .collect();
        // Resolve every frame to the world by walking the tree, as a viewer does.
        let resolve = |frame: &str| -> Isometry3<f64> {
            let mut pose = Isometry3::identity();
            let mut f = frame;
            let mut hops = 0;
            while f != "world" {
                let (parent, t) = edges
                    .get(f)
                    .unwrap_or_else(|| panic!("t = {}: frame {f:?} has no transform", r.time));
                pose = t * pose;
                f = parent;
                hops += 1;
                assert!(hops <= model.links.len(), "a cycle in /tf");
            }
            pose
        };
        let q: Vec<f64> = r.joints.iter().map(|s| s.position).collect();
        let fk = model.forward_kinematics(&q);
        for (i, link) in model.links.iter().enumerate() {
            let got = resolve(&link.name);
            let d_rapier = pose_diff(&got, &r.link_poses[i]);
            let d_fk = pose_diff(&got, &fk[i]);
            worst.0 = worst.0.max(d_rapier);
            worst.1 = worst.1.max(d_fk);
            assert!(
                d_rapier <= 1e-12,
                "t = {}: /tf pose of {} differs from rapier's by {d_rapier:e}",
                r.time,
                link.name
            );
            assert!(
                d_fk <= 1e-12,
                "t = {}: /tf pose of {} differs from model.forward_kinematics by {d_fk:e}",
                r.time,
                link.name
            );
        }
        // Each joint's relative transform is the joint's own motion at its position.
        for (j, joint) in model.joints.iter().enumerate() {
            let rel = resolve(&model.links[joint.parent].name).inverse()
                * resolve(&model.links[joint.child].name);
            let d = pose_diff(&rel, &joint.child_in_parent(q[j]));
            worst.2 = worst.2.max(d);
            assert!(
                d <= 1e-12,
                "t = {}: parent-to-child transform of {} differs from the joint at q = {} by {d:e}",
                r.time,
                joint.name,
                q[j]
            );
        }
        n += 1;
    }
    assert_eq!(n, 501, "/tf messages");
    println!(
        "tf chain: {n} instants; largest difference vs rapier {:e}, vs model FK {:e}, \
         joint transforms {:e}",
        worst.0, worst.1, worst.2
    );
    cleanup(&[&path]);
}

// ---------------------------------------------------------------------------------------------
// 6. A run that stops early leaves a readable file.
// ---------------------------------------------------------------------------------------------

#[test]
fn a_run_failing_part_way_leaves_a_readable_file() {
    let dt = 1e-4;
    let (model, mut sc) = seed_case(dt, 0.5);
    let law = TimeFunction::parse("sqrt(0.02049 - t)", "x").unwrap();
    sc.set_drive(&model, "joint_b", Drive::Prescribed(law.clone()))
        .unwrap();
    // The law is first non-finite at t = 205·dt. Simulation::advance for step n evaluates the
    // law at t_{n+1}, so step 204 fails while stepping, and steps 0..=203 are delivered.
    let first_bad = (0usize..)
        .find(|k| law.value(*k as f64 * dt).is_err())
        .unwrap();
    assert_eq!(first_bad, 205, "the law's first non-finite instant");
    let delivered_expected = first_bad - 1;

    // The same in memory: how many instants are delivered, and which error.
    let mut sim = Simulation::new(Arc::new(model.clone()), sc.clone()).unwrap();
    let mut delivered = Vec::new();
    let mem_err = sim
        .run(|r| {
            delivered.push(r.step);
            Ok(())
        })
        .expect_err("the in-memory run must fail");
    assert_eq!(
        delivered,
        (0..delivered_expected).collect::<Vec<_>>(),
        "in-memory steps delivered before the failure ({mem_err})"
    );

    let path = tmp_path("fails-part-way");
    let err = run_logged(&model, &sc, &path, Some(10000.0), None)
        .expect_err("the run must fail when the law becomes non-finite");
    match &err {
        Error::Expression { context, .. } => {
            let t: f64 = context
                .rsplit("at t = ")
                .next()
                .unwrap_or_default()
                .trim_end_matches(" s")
                .parse()
                .unwrap_or_else(|e| panic!("error context {context:?}: {e}"));
            assert!(
                (t - first_bad as f64 * dt).abs() < 1e-12,
                "the error names t = {t}, expected {}",
                first_bad as f64 * dt
            );
        }
        other => panic!("expected Error::Expression, got {other:?}"),
    }
    assert_eq!(
        err.to_string(),
        mem_err.to_string(),
        "the logged run fails differently from the in-memory one"
    );
    let bytes = std::fs::read(&path).expect("the log of a failed run must exist");
    let s = summary(&bytes);
    let times = decode_all(&bytes);
    let want: Vec<u64> = (0..delivered_expected as u64)
        .map(|k| ns(k as f64 * dt))
        .collect();
    // Display at 100 Hz: steps 0, 100 and 200; the run never reached a last instant.
    let display = display_times(dt, delivered_expected as u64 - 1, 100, false);
    assert_eq!(display, [0, 10_000_000, 20_000_000]);
    check_counts(&times, &want, &display, "failed run");
    let st = s.stats.as_ref().expect("statistics");
    assert_eq!(
        st.message_count,
        16 * delivered_expected as u64 + 2 * 3 + 2,
        "message count"
    );
    assert_eq!(
        st.message_end_time,
        ns((delivered_expected - 1) as f64 * dt),
        "the last message is the last delivered step"
    );
    assert_eq!(s.attachment_indexes.len(), 1, "attachment");
    assert_eq!(s.metadata_indexes.len(), 3, "metadata");
    println!(
        "failed run: {err}; {} steps logged, {} messages, {} bytes",
        delivered_expected,
        st.message_count,
        bytes.len()
    );
    cleanup(&[&path]);
}

#[test]
fn an_interrupted_run_leaves_a_readable_file() {
    let (model, sc) = seed_case(1e-4, 0.5);
    let path = tmp_path("interrupted");
    let flag = std::sync::atomic::AtomicBool::new(true);
    let err = run_logged(&model, &sc, &path, None, Some(&flag))
        .expect_err("an interrupted run must return an error");
    match err {
        Error::Interrupted { time } => assert_eq!(time, 0.0, "interrupted at"),
        other => panic!("expected Error::Interrupted, got {other:?}"),
    }
    let bytes = std::fs::read(&path).expect("the log of an interrupted run must exist");
    let s = summary(&bytes);
    // The flag is checked before step 0 is logged: no per-step message at all.
    let times = decode_all(&bytes);
    check_counts(&times, &[], &[], "interrupted run");
    let st = s.stats.as_ref().expect("statistics");
    assert_eq!(st.message_count, 2, "only /robot and /robot_description");
    assert_eq!(s.channels.len(), channel_table().len(), "channels");
    assert_eq!(s.attachment_indexes.len(), 1, "attachment");
    assert_eq!(s.metadata_indexes.len(), 3, "metadata");
    println!("interrupted run: {} bytes", bytes.len());
    cleanup(&[&path]);
}

// ---------------------------------------------------------------------------------------------
// 7. Determinism.
// ---------------------------------------------------------------------------------------------

fn records(bytes: &[u8]) -> Vec<(u8, Vec<u8>)> {
    mcap::read::LinearReader::new(bytes)
        .expect("linear reader")
        .map(|r| {
            let r = r.expect("record");
            (r.opcode(), format!("{r:?}").into_bytes())
        })
        .collect()
}

#[test]
fn the_same_inputs_give_the_same_bytes() {
    let (pa, a, _) = seed_file("determinism-a", None);
    let (pb, b, _) = seed_file("determinism-b", None);
    if a != b {
        let first = a.iter().zip(&b).position(|(x, y)| x != y);
        let (ra, rb) = (records(&a), records(&b));
        let diffs: Vec<String> = ra
            .iter()
            .zip(&rb)
            .enumerate()
            .filter(|(_, (x, y))| x != y)
            .take(5)
            .map(|(i, (x, y))| {
                format!(
                    "record #{i} (opcode 0x{:02x}): {} vs {}",
                    x.0,
                    String::from_utf8_lossy(&x.1[..x.1.len().min(300)]),
                    String::from_utf8_lossy(&y.1[..y.1.len().min(300)])
                )
            })
            .collect();
        panic!(
            "two identical runs wrote different files: {} vs {} bytes, first differing byte {first:?}, \
             {} vs {} records; differing records: {diffs:#?}",
            a.len(),
            b.len(),
            ra.len(),
            rb.len()
        );
    }
    println!("determinism: two runs wrote the same {} bytes", a.len());
    cleanup(&[&pa, &pb]);
}

// ---------------------------------------------------------------------------------------------
// 8. A write error is an error, not a panic.
// ---------------------------------------------------------------------------------------------

fn expect_log_error(path: &Path) {
    let (model, sc) = seed_case(1e-3, 0.01);
    let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        run_logged(&model, &sc, path, None, None)
    }))
    .unwrap_or_else(|_| panic!("writing a log to {path:?} panicked instead of returning an error"));
    match result {
        Err(e @ Error::Log { .. }) => {
            let Error::Log { path: p, message } = &e else {
                unreachable!()
            };
            assert_eq!(p, path, "Error::Log names another path ({message})");
            let text = e.to_string();
            assert!(
                text.contains(&path.display().to_string()),
                "the error message does not name the path: {text}"
            );
            println!("write error for {path:?}: {text}");
        }
        Err(other) => panic!("expected Error::Log for {path:?}, got {other:?}"),
        Ok(_) => panic!("writing a log to {path:?} succeeded"),
    }
}

#[test]
fn a_write_error_is_a_clear_error() {
    expect_log_error(Path::new("/nonexistent-dir/x.mcap"));
    // A path that is a folder.
    let dir = std::env::temp_dir();
    expect_log_error(&dir);
}

/// A run with free joints logs the reference motion and the deviation from it: the
/// cart-pendulum (robots/cart_pendulum.toml, 0.5 s at dt = 1e-3, logged at 100 Hz). The pivot's
/// `/analytic/joint_states` position must be the closed form, (m l² + I) θ̈ = −m g l sin θ −
/// m l ẍ cos θ with x = 0.2 sin 3t (the file's axis makes these signs exact), integrated here
/// by RK4 at 1e-5 s; the reference's own RK4 at 1 ms is within ~1e-10 of it. `/error/joint_states`
/// must be `/joint_states` minus it, and the pivot's `/wrench` carries a `limit` of 0 (no stop).
#[test]
fn the_reference_motion_and_its_deviation_are_logged() {
    let path_toml = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots/cart_pendulum.toml");
    let f = kinetostat::run::scenario_file::ScenarioFile::read(&path_toml).unwrap();
    let mut sc = f.scenario.clone();
    sc.dt = 1e-3;
    sc.duration = 0.5;
    let path = tmp_path("reference_motion");
    run_logged(&f.model, &sc, &path, Some(100.0), None).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let s = summary(&bytes);
    let desc = descriptors(&s);
    let msgs = messages(&bytes);
    let topics = by_topic(&msgs);
    let pivot_of = |m: &mcap::Message| -> (f64, f64) {
        let d = &desc[&m.channel.schema.as_ref().unwrap().id];
        let msg = decode_pb(d, &m.data, &m.channel.topic);
        let joints = list_of(&msg, "joints", &m.channel.topic);
        let pivot = joints
            .iter()
            .filter_map(|v| v.as_message())
            .find(|j| str_of(j, "name", "joint") == "pivot")
            .expect("the pivot is in the message")
            .clone();
        (
            f64_of(&pivot, "position", "pivot"),
            f64_of(&pivot, "velocity", "pivot"),
        )
    };
    let (sim, refm, err) = (
        &topics["/joint_states"],
        &topics["/analytic/joint_states"],
        &topics["/error/joint_states"],
    );
    assert_eq!(refm.len(), 51, "one reference message per logged instant");
    assert_eq!(err.len(), refm.len());
    // The closed form by RK4.
    let (m, l, i, g) = (1.0, 0.5, 1e-6, 9.81);
    let acc = |t: f64, th: f64| {
        let xdd = -1.8 * (3.0 * t).sin();
        (-m * g * l * th.sin() - m * l * xdd * th.cos()) / (m * l * l + i)
    };
    let h = 1e-5;
    let (mut t, mut th, mut om) = (0.0f64, 0.0f64, 0.0f64);
    let mut worst = 0.0f64;
    for ((ms, mr), me) in sim.iter().zip(refm.iter()).zip(err.iter()) {
        let at = ms.log_time as f64 * 1e-9;
        while t < at - 0.5 * h {
            let k1 = (om, acc(t, th));
            let k2 = (om + 0.5 * h * k1.1, acc(t + 0.5 * h, th + 0.5 * h * k1.0));
            let k3 = (om + 0.5 * h * k2.1, acc(t + 0.5 * h, th + 0.5 * h * k2.0));
            let k4 = (om + h * k3.1, acc(t + h, th + h * k3.0));
            th += h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            om += h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
            t += h;
        }
        assert_eq!(ms.log_time, mr.log_time);
        assert_eq!(ms.log_time, me.log_time);
        let (qs, vs) = pivot_of(ms);
        let (qr, vr) = pivot_of(mr);
        let (qe, ve) = pivot_of(me);
        worst = worst.max((qr - th).abs()).max((vr - om).abs());
        assert_eq!(qe, qs - qr, "position deviation at t = {at}");
        assert_eq!(ve, vs - vr, "velocity deviation at t = {at}");
    }
    assert!(
        worst < 1e-8,
        "reference motion off the closed form by {worst:e}"
    );
    for m in &topics["/wrench/pivot"] {
        let d = &desc[&m.channel.schema.as_ref().unwrap().id];
        let msg = decode_pb(d, &m.data, "/wrench/pivot");
        assert_eq!(f64_of(&msg, "limit", "/wrench/pivot"), 0.0);
    }
    cleanup(&[&path]);
}

/// A run with a joint stop logs each impact at its own instant, whatever the rate: a pendulum
/// (m = 1 kg, centre of mass 0.5 m out, own inertia 0.01 kg m², so J = 0.26 kg m²) let go at
/// 1.5 rad falls onto its stop at 0.3 rad, logged at 100 Hz with dt = 1e-3 s. `/impulse/pivot`
/// has one message, at the impact's step, whose stop impulse is J·θ̇ at arrival, θ̇ =
/// sqrt(2 m g l (cos 0.3 − cos 1.5) / J) by energy (first order in dt: within 1% at 1 ms), and
/// equal to the in-memory run's; that instant's `/joint_states` is logged too.
#[test]
fn impacts_at_joint_stops_are_logged_at_their_instant() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/stop_pendulum.urdf");
    let model = Model::from_urdf_file(&path).unwrap();
    let mut sc = Scenario::hold_still(&model, 1e-3, 1.0);
    sc.drives[0] = kinetostat::drive::scenario::Drive::Effort {
        effort: kinetostat::drive::motion::TimeFunction::constant(0.0),
        q0: 1.5,
        v0: 0.0,
    };
    let mut sim =
        kinetostat::dynamics::sim::Simulation::new(Arc::new(model.clone()), sc.clone()).unwrap();
    let mut impacts = Vec::new();
    sim.run(|r| {
        if !r.impulses.is_empty() {
            impacts.push((ns(r.time), r.impulses[0].limit));
        }
        Ok(())
    })
    .unwrap();
    assert_eq!(impacts.len(), 1, "one impact in memory");
    let path = tmp_path("impacts");
    run_logged(&model, &sc, &path, Some(100.0), None).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let s = summary(&bytes);
    let desc = descriptors(&s);
    let msgs = messages(&bytes);
    let topics = by_topic(&msgs);
    let imp = &topics["/impulse/pivot"];
    assert_eq!(imp.len(), 1, "one impact logged");
    let m = imp[0];
    assert_eq!(m.log_time, impacts[0].0, "at the impact's instant");
    assert_ne!(
        m.log_time % 10_000_000,
        0,
        "an instant the 100 Hz rate would not log"
    );
    let d = &desc[&m.channel.schema.as_ref().unwrap().id];
    let got = f64_of(
        &decode_pb(d, &m.data, "/impulse/pivot"),
        "limit",
        "/impulse/pivot",
    );
    assert_eq!(got, impacts[0].1, "the in-memory impulse");
    let j = 0.26;
    let want = j * (2.0 * 9.81 * 0.5 * (0.3f64.cos() - 1.5f64.cos()) / j).sqrt();
    assert!(
        (got - want).abs() < 0.01 * want,
        "impulse {got} N*m*s, closed form {want}"
    );
    assert!(
        topics["/joint_states"]
            .iter()
            .any(|x| x.log_time == m.log_time),
        "the impact's instant is logged whole"
    );
    cleanup(&[&path]);
}

// ---------------------------------------------------------------------------------------------
// 8. Compression: lz4 and uncompressed chunks hold the same messages as zstd ones.
// ---------------------------------------------------------------------------------------------

#[test]
fn every_compression_holds_the_same_messages() {
    use kinetostat::output::log::Compression;
    let (model, sc) = seed_case(1e-4, 0.05);
    let mut files = Vec::new();
    for c in [Compression::Zstd, Compression::Lz4, Compression::None] {
        let path = tmp_path(&format!("compression-{}", c.name()));
        let mut lo = LogOptions::new(&path);
        lo.hz = Some(1e4);
        lo.compression = c;
        kinetostat::run::simulate_with(
            Arc::new(model.clone()),
            sc.clone(),
            &RunOptions {
                log: Some(lo),
                ..Default::default()
            },
        )
        .unwrap_or_else(|e| panic!("{}: {e}", c.name()));
        let bytes = std::fs::read(&path).unwrap();
        // Every chunk says how it is compressed (MCAP names no compression "").
        let want = if c == Compression::None { "" } else { c.name() };
        let s = summary(&bytes);
        assert!(!s.chunk_indexes.is_empty(), "{}: chunks", c.name());
        for ci in &s.chunk_indexes {
            assert_eq!(ci.compression, want, "{}: chunk compression", c.name());
        }
        let msgs: Vec<(String, u64, Vec<u8>)> = messages(&bytes)
            .into_iter()
            .map(|m| (m.channel.topic.clone(), m.log_time, m.data.to_vec()))
            .collect();
        // 501 logged instants of 16 channels, the display channels at 0, 10, ..., 50 ms.
        assert_eq!(msgs.len(), 501 * 16 + 6 * 2 + 2, "{}: messages", c.name());
        println!("{}: {} bytes", c.name(), bytes.len());
        files.push((c, path, msgs, bytes.len()));
    }
    let (zstd, lz4, none) = (&files[0], &files[1], &files[2]);
    assert!(
        lz4.2 == zstd.2 && none.2 == zstd.2,
        "the messages (topic, time, bytes) differ between compressions"
    );
    assert!(
        zstd.3 < lz4.3 && lz4.3 < none.3,
        "sizes: zstd {} lz4 {} none {}",
        zstd.3,
        lz4.3,
        none.3
    );
    for f in &files {
        cleanup(&[&f.1]);
    }
}

// ---------------------------------------------------------------------------------------------
// 9. Actuators: `/actuator/<joint>` against the same log's joint state, by hand.
// ---------------------------------------------------------------------------------------------

// The seed arm with a gearbox and motor on joint A (the scenario of tests/it/actuators.rs).
use crate::common::seed_actuator;
use seed_actuator::{
    CC as ACT_CC, CV as ACT_CV, ETA_B as ACT_ETA_B, ETA_D as ACT_ETA_D, J as ACT_J, KT as ACT_KT,
    N as ACT_N, R as ACT_R,
};

fn actuated_seed_scenario(dt: f64, duration: f64) -> String {
    seed_actuator::scenario(dt, duration, 0.1, 400.0)
}

/// The motor's side by hand, from the joint's effort τ, velocity q̇ and acceleration q̈ (the
/// formulas of `kinetostat::drive::actuator`'s module docs, no joint-side friction): (ω, τ_m, I, I²R,
/// τ_m ω, τ_out, driving).
fn motor_by_hand(tau: f64, qd: f64, qdd: f64) -> [f64; 7] {
    let sign = |x: f64| {
        if x > 0.0 {
            1.0
        } else if x < 0.0 {
            -1.0
        } else {
            0.0
        }
    };
    let w = ACT_N * qd;
    let out = tau;
    let driving = out * qd >= 0.0;
    let load = if driving {
        out / (ACT_N * ACT_ETA_D)
    } else {
        out * ACT_ETA_B / ACT_N
    };
    let tm = load + ACT_J * ACT_N * qdd + (ACT_CV * w + ACT_CC * sign(w));
    let i = tm / ACT_KT;
    [
        w,
        tm,
        i,
        i * i * ACT_R,
        tm * w,
        out,
        f64::from(u8::from(driving)),
    ]
}

/// `/actuator/joint_a` of the seed arm with a motor on joint A (dt = 1e-3 s over 1.5 s, every
/// step logged): one `actuator.Actuator` message per logged instant, each field equal to the
/// motor's numbers worked out by hand from the same instant's `/joint_states` (velocity,
/// acceleration, effort of joint_a) to 1e-9 relative, the friction 0 (a prescribed joint);
/// no channel for the joints without an actuator; the layout plots the motor torque. With a
/// lead screw on the prismatic joint B as well (no k_t), `/actuator/joint_b` is a
/// `linearactuator.LinearActuator` (joint side in N) without current or copper loss, its
/// values by hand likewise. A run without actuators has no `/actuator/` channel and no
/// actuator schema.
#[test]
fn actuator_channels_hold_the_motor_side() {
    use kinetostat::run::scenario_file::{RobotSource, ScenarioFile};
    let robots = Path::new(env!("CARGO_MANIFEST_DIR")).join("robots");
    let f = ScenarioFile::parse(
        &actuated_seed_scenario(1e-3, 1.5),
        "actuator.toml",
        Some(&robots),
        RobotSource::Files,
    )
    .unwrap_or_else(|e| panic!("the actuator scenario reads: {e}"));
    let ja = f.model.joint_index("joint_a").expect("joint_a");
    let a = f.scenario.actuators[ja]
        .as_ref()
        .expect("joint_a's actuator");
    assert_eq!(a.joint_friction, 0.0, "no joint-side friction in this case");
    let path = tmp_path("actuator");
    run_logged(&f.model, &f.scenario, &path, None, None)
        .unwrap_or_else(|e| panic!("the actuator run with a log failed: {e}"));
    let bytes = std::fs::read(&path).unwrap();
    let s = summary(&bytes);
    let desc = descriptors(&s);

    // The channels: one for joint_a, none for the others; its schema and fields.
    let actuator_topics: Vec<&str> = s
        .channels
        .values()
        .map(|c| c.topic.as_str())
        .filter(|t| t.starts_with("/actuator/"))
        .collect();
    assert_eq!(actuator_topics, ["/actuator/joint_a"], "actuator channels");
    let ch = s
        .channels
        .values()
        .find(|c| c.topic == "/actuator/joint_a")
        .unwrap();
    assert_eq!(ch.message_encoding, "protobuf");
    let sch = ch.schema.as_ref().expect("a schema");
    assert_eq!(sch.name, "actuator.Actuator");
    let own = km::Actuator::get_schema().expect("a protobuf type has a schema");
    assert!(
        sch.data.as_ref() == own.data.as_ref(),
        "the derive's schema"
    );
    assert_eq!(
        shape(&descriptor(sch)),
        "{copper_loss_w: double, current_a: double, friction_nm: double, output_nm: double, \
         power_w: double, speed_rad_s: double, torque_nm: double}"
    );
    assert_eq!(
        s.schemas
            .values()
            .filter(|x| x.name.ends_with("ctuator"))
            .count(),
        1,
        "one actuator schema (no prismatic joint has an actuator)"
    );

    // Every value against the hand formulas on the same instant's joint state.
    let msgs = messages(&bytes);
    let topics = by_topic(&msgs);
    let states = &topics["/joint_states"];
    let motors = &topics["/actuator/joint_a"];
    assert_eq!(states.len(), 1501, "every step of 1.5 s at 1 ms is logged");
    assert_eq!(
        motors.iter().map(|m| m.log_time).collect::<Vec<_>>(),
        states.iter().map(|m| m.log_time).collect::<Vec<_>>(),
        "one /actuator/joint_a message per logged instant"
    );
    let names = [
        "speed_rad_s",
        "torque_nm",
        "current_a",
        "copper_loss_w",
        "power_w",
        "output_nm",
    ];
    let mut worst = [0.0f64; 6];
    let (mut driving, mut back) = (0, 0);
    for (ms, mm) in states.iter().zip(motors.iter()) {
        let at = format!("/actuator/joint_a at {} ns", mm.log_time);
        let js = decode_pb(
            &desc[&ms.channel.schema.as_ref().unwrap().id],
            &ms.data,
            &at,
        );
        let joint = list_of(&js, "joints", &at)[ja]
            .as_message()
            .expect("a joint is a message")
            .clone();
        assert_eq!(str_of(&joint, "name", &at), "joint_a");
        let (qd, qdd, tau) = (
            f64_of(&joint, "velocity", &at),
            f64_of(&joint, "acceleration", &at),
            f64_of(&joint, "effort", &at),
        );
        let want = motor_by_hand(tau, qd, qdd);
        if want[6] == 1.0 {
            driving += 1;
        } else {
            back += 1;
        }
        let m = decode_pb(&desc[&sch.id], &mm.data, &at);
        for (k, name) in names.iter().enumerate() {
            // (Presence is tracked for the optional fields only; proto3 reads a zero double
            // of the others as unset.)
            if matches!(*name, "current_a" | "copper_loss_w") {
                assert!(
                    m.has_field_by_name(name),
                    "{at}: {name} is absent (k_t and R are given)"
                );
            }
            let got = f64_of(&m, name, &at);
            let rel = (got - want[k]).abs() / want[k].abs().max(1e-12);
            worst[k] = worst[k].max(rel);
            assert!(
                rel <= 1e-9,
                "{at}: {name} = {got:e}, by hand {:e} (relative {rel:e})",
                want[k]
            );
        }
        assert_eq!(
            f64_of(&m, "friction_nm", &at),
            0.0,
            "{at}: no Coulomb friction force on a prescribed joint"
        );
    }
    println!(
        "/actuator/joint_a: {} messages, {driving} driving and {back} back-driven instants; \
         worst relative differences from the hand formulas {:?}",
        motors.len(),
        names.iter().zip(worst).collect::<Vec<_>>()
    );
    assert!(
        driving > 100 && back > 100,
        "both directions of power flow ({driving} driving, {back} back-driven)"
    );

    // The layout plots the motor torque, and every one of its paths resolves in the file.
    let layout_text =
        std::fs::read_to_string(kinetostat::output::layout::layout_path(&path)).unwrap();
    assert!(
        layout_text.contains("\"/actuator/joint_a.torque_nm\""),
        "the layout plots /actuator/joint_a.torque_nm"
    );
    check_layout(
        &serde_json::from_str(&layout_text).unwrap(),
        &bytes,
        "actuator run",
    );

    // A prismatic joint's actuator (joint_b, a lead screw of 10 mm, 2π/0.01 rad/m, no k_t):
    // `linearactuator.LinearActuator`, the joint side in N, no current or copper loss.
    let lead = 2.0 * PI / 0.01;
    let text = actuated_seed_scenario(1e-3, 0.1).replace(
        "[[loads]]",
        &format!("[joints.joint_b.actuator]\nratio = {lead}\nrotor_inertia = 1e-6\n[[loads]]"),
    );
    let f = ScenarioFile::parse(&text, "actuator.toml", Some(&robots), RobotSource::Files)
        .unwrap_or_else(|e| panic!("the two-actuator scenario reads: {e}"));
    let jb = f.model.joint_index("joint_b").expect("joint_b");
    let both = tmp_path("actuator-linear");
    run_logged(&f.model, &f.scenario, &both, None, None).unwrap();
    let bbytes = std::fs::read(&both).unwrap();
    let bs = summary(&bbytes);
    let bdesc = descriptors(&bs);
    let mut names: Vec<(&str, &str)> = bs
        .channels
        .values()
        .filter(|c| c.topic.starts_with("/actuator/"))
        .map(|c| (c.topic.as_str(), c.schema.as_ref().unwrap().name.as_str()))
        .collect();
    names.sort();
    assert_eq!(
        names,
        [
            ("/actuator/joint_a", "actuator.Actuator"),
            ("/actuator/joint_b", "linearactuator.LinearActuator")
        ]
    );
    let bmsgs = messages(&bbytes);
    let btopics = by_topic(&bmsgs);
    let (states, linear) = (&btopics["/joint_states"], &btopics["/actuator/joint_b"]);
    assert_eq!(linear.len(), states.len(), "one message per logged instant");
    let lsid = linear[0].channel.schema.as_ref().unwrap().id;
    assert_eq!(
        shape(&bdesc[&lsid]),
        "{copper_loss_w: double, current_a: double, friction_n: double, output_n: double, \
         power_w: double, speed_rad_s: double, torque_nm: double}"
    );
    for (ms, mm) in states.iter().zip(linear.iter()) {
        let at = format!("/actuator/joint_b at {} ns", mm.log_time);
        let js = decode_pb(
            &bdesc[&ms.channel.schema.as_ref().unwrap().id],
            &ms.data,
            &at,
        );
        let joint = list_of(&js, "joints", &at)[jb]
            .as_message()
            .unwrap()
            .clone();
        let (qd, qdd, tau) = (
            f64_of(&joint, "velocity", &at),
            f64_of(&joint, "acceleration", &at),
            f64_of(&joint, "effort", &at),
        );
        // Efficiency 1, no friction: τ_m = F/N + J N s̈.
        let (w, tm) = (lead * qd, tau / lead + 1e-6 * lead * qdd);
        let m = decode_pb(&bdesc[&lsid], &mm.data, &at);
        for (name, want) in [
            ("speed_rad_s", w),
            ("torque_nm", tm),
            ("power_w", tm * w),
            ("output_n", tau),
        ] {
            let got = f64_of(&m, name, &at);
            assert!(
                (got - want).abs() <= 1e-9 * want.abs().max(1e-12),
                "{at}: {name} = {got:e}, by hand {want:e}"
            );
        }
        assert_eq!(f64_of(&m, "friction_n", &at), 0.0, "{at}: friction_n");
        for name in ["current_a", "copper_loss_w"] {
            assert!(
                !m.has_field_by_name(name),
                "{at}: {name} is written, but k_t is not given"
            );
        }
    }

    // A run without actuators: no actuator channel, no actuator schema.
    let (model, sc) = seed_case(1e-3, 0.1);
    let plain = tmp_path("no-actuator");
    run_logged(&model, &sc, &plain, None, None).unwrap();
    let pbytes = std::fs::read(&plain).unwrap();
    let ps = summary(&pbytes);
    assert!(
        ps.channels
            .values()
            .all(|c| !c.topic.starts_with("/actuator")),
        "a run without actuators has no /actuator/ channel"
    );
    assert!(
        ps.schemas.values().all(|x| !x.name.contains("ctuator")),
        "nor an actuator schema"
    );
    assert!(
        !std::fs::read_to_string(kinetostat::output::layout::layout_path(&plain))
            .unwrap()
            .contains("/actuator/")
    );
    cleanup(&[&path, &both, &plain]);
}
