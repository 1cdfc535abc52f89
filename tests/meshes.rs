//! Mesh visuals as URDF files write them: `package://` paths found through the package path
//! list, relative paths against the URDF's folder; found meshes go into the log's `/robot` as
//! model primitives, missing ones give a warning and are not drawn (the dynamics never need
//! them).

use foxglove::Decode;
use kinetostat::model::Model;
use kinetostat::report::{LogOptions, RunOptions, simulate_with};
use kinetostat::scenario_file::hold_still_scenario;
use std::sync::Arc;

#[test]
fn meshes_are_found_by_package_path_and_relative_path() {
    let dir = std::env::temp_dir().join(format!("kinetostat-meshes-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("share/arm_description/meshes")).unwrap();
    std::fs::create_dir_all(dir.join("robot/meshes")).unwrap();
    std::fs::write(
        dir.join("share/arm_description/meshes/base.stl"),
        b"solid x\nendsolid x\n",
    )
    .unwrap();
    std::fs::write(dir.join("robot/meshes/link.stl"), b"solid y\nendsolid y\n").unwrap();
    let urdf = r#"<robot name="meshy">
  <link name="base"><visual><geometry><mesh filename="package://arm_description/meshes/base.stl"/></geometry></visual></link>
  <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="arm">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="meshes/link.stl" scale="0.001 0.001 0.001"/></geometry></visual>
    <visual><geometry><mesh filename="package://missing_pkg/nothing.dae"/></geometry></visual>
  </link>
</robot>"#;
    let urdf_path = dir.join("robot/meshy.urdf");
    std::fs::write(&urdf_path, urdf).unwrap();
    let model = Model::from_urdf_file(&urdf_path).unwrap();
    let scenario = hold_still_scenario(&model, 1e-3, 0.002);
    let out = dir.join("run.mcap");
    let options = RunOptions {
        log: Some(LogOptions {
            path: out.clone(),
            hz: None,
            package_paths: vec![dir.join("share")],
        }),
        ..Default::default()
    };
    let (_, summary) = simulate_with(Arc::new(model), scenario, &options).unwrap();
    let summary = summary.unwrap();
    assert_eq!(summary.warnings.len(), 1, "{:?}", summary.warnings);
    assert!(
        summary.warnings[0].contains("package://missing_pkg/nothing.dae"),
        "{:?}",
        summary.warnings
    );
    let bytes = std::fs::read(&out).unwrap();
    let mut urls = Vec::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        if m.channel.topic == "/robot" {
            let scene = foxglove::messages::SceneUpdate::decode(&m.data[..]).unwrap();
            for e in &scene.entities {
                for model in &e.models {
                    urls.push((e.frame_id.clone(), model.url.clone(), model.scale));
                }
            }
        }
    }
    assert_eq!(urls.len(), 2, "{urls:?}");
    let base = urls.iter().find(|u| u.0 == "base").expect("base mesh");
    assert!(
        base.1.starts_with("file://") && base.1.ends_with("share/arm_description/meshes/base.stl"),
        "{base:?}"
    );
    let arm = urls.iter().find(|u| u.0 == "arm").expect("arm mesh");
    assert!(arm.1.ends_with("robot/meshes/link.stl"), "{arm:?}");
    assert_eq!(arm.2.as_ref().map(|s| s.x), Some(0.001));
    let _ = std::fs::remove_dir_all(&dir);
}
