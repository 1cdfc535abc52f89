//! Opening a run file: the channels and their schemas, the robot's description and meshes,
//! the attached URDF and the metadata records, written before the first step.

use super::*;

impl LogWriter {
    /// Creates the file and writes the channels, the robot, the description, the attachment and
    /// the metadata.
    /// `lagrange`: the run has the seed's Lagrange solution (channels `/analytic/lagrange`,
    /// `/error/lagrange`).
    pub(super) fn create(setup: &LogSetup, lagrange: bool) -> Result<LogWriter> {
        let path = setup.path.to_path_buf();
        let file = File::create(&path)
            .map_err(|e| log_error(&path, format!("cannot create the file: {e}")))?;
        let (comp, level) = match setup.compression {
            Compression::Zstd => (Some(mcap::Compression::Zstd), 3),
            // lz4's default (fast) level.
            Compression::Lz4 => (Some(mcap::Compression::Lz4), 0),
            Compression::None => (None, 0),
        };
        let options = mcap::WriteOptions::new()
            .compression(comp)
            .compression_level(level)
            .compression_threads(0)
            .chunk_size(Some(1 << 20))
            .profile("")
            .library(format!("kinetostat {}", env!("CARGO_PKG_VERSION")));
        let mut writer = options
            .create(BufWriter::new(file))
            .map_err(|e| mcap_error(&path, e))?;
        let model = setup.model;
        let add_schema =
            |w: &mut mcap::Writer<BufWriter<File>>, name: &str, enc: &str, data: &[u8]| {
                w.add_schema(name, enc, data)
                    .map_err(|e| mcap_error(&path, e))
            };
        let proto = |s: Option<foxglove::Schema>| s.expect("foxglove messages have schemas");
        let tf_schema = proto(fm::FrameTransforms::get_schema());
        let scene_schema = proto(fm::SceneUpdate::get_schema());
        let tf_sid = add_schema(
            &mut writer,
            &tf_schema.name,
            &tf_schema.encoding,
            &tf_schema.data,
        )?;
        let scene_sid = add_schema(
            &mut writer,
            &scene_schema.name,
            &scene_schema.encoding,
            &scene_schema.data,
        )?;
        let add_derived = |w: &mut mcap::Writer<BufWriter<File>>, schema: foxglove::Schema| {
            add_schema(w, &schema.name, &schema.encoding, &schema.data)
        };
        let js_sid = add_derived(&mut writer, proto(JointStates::get_schema()))?;
        let wrench_sid = add_derived(&mut writer, proto(Wrench::get_schema()))?;
        let desc_sid = add_derived(&mut writer, proto(RobotDescription::get_schema()))?;
        let none = BTreeMap::new();
        let add_channel =
            |w: &mut mcap::Writer<BufWriter<File>>, sid: u16, topic: &str, enc: &str| {
                w.add_channel(sid, topic, enc, &none)
                    .map_err(|e| mcap_error(&path, e))
            };
        let tf = add_channel(&mut writer, tf_sid, "/tf", "protobuf")?;
        let robot = add_channel(&mut writer, scene_sid, "/robot", "protobuf")?;
        let loads = add_channel(&mut writer, scene_sid, "/loads", "protobuf")?;
        let labels = add_channel(&mut writer, scene_sid, "/labels", "protobuf")?;
        let joint_states = add_channel(&mut writer, js_sid, "/joint_states", "protobuf")?;
        let description = add_channel(&mut writer, desc_sid, "/robot_description", "protobuf")?;
        let mut wrench = Vec::new();
        let mut analytic = vec![None; model.joints.len()];
        let mut error = vec![None; model.joints.len()];
        for j in &model.joints {
            wrench.push(add_channel(
                &mut writer,
                wrench_sid,
                &format!("/wrench/{}", j.name),
                "protobuf",
            )?);
        }
        let mut closure = Vec::new();
        for c in &setup.scenario.closures {
            let w = add_channel(
                &mut writer,
                wrench_sid,
                &format!("/wrench/{}", c.name),
                "protobuf",
            )?;
            let refs = if setup.analytic {
                Some((
                    add_channel(
                        &mut writer,
                        wrench_sid,
                        &format!("/analytic/{}", c.name),
                        "protobuf",
                    )?,
                    add_channel(
                        &mut writer,
                        wrench_sid,
                        &format!("/error/{}", c.name),
                        "protobuf",
                    )?,
                ))
            } else {
                None
            };
            closure.push((w, refs));
        }
        let mut lagrange_channels = None;
        if setup.analytic {
            for (j, joint) in model.joints.iter().enumerate() {
                let name = &joint.name;
                analytic[j] = Some(add_channel(
                    &mut writer,
                    wrench_sid,
                    &format!("/analytic/{name}"),
                    "protobuf",
                )?);
                error[j] = Some(add_channel(
                    &mut writer,
                    wrench_sid,
                    &format!("/error/{name}"),
                    "protobuf",
                )?);
            }
        }
        // Joint stops: a free joint with a <limit>.
        // (A loop's passive joints follow the closures: no stop acts on them.)
        let on_loops = crate::drive::closure::on_loops(model, &setup.scenario.closures);
        let has_stops = model
            .joints
            .iter()
            .zip(&setup.scenario.drives)
            .enumerate()
            .any(|(k, (j, d))| {
                j.limit.is_some()
                    && !on_loops[k]
                    && matches!(d, crate::drive::scenario::Drive::Effort { .. })
            });
        let mut impulse = Vec::new();
        if has_stops {
            for j in &model.joints {
                impulse.push(add_channel(
                    &mut writer,
                    wrench_sid,
                    &format!("/impulse/{}", j.name),
                    "protobuf",
                )?);
            }
        }
        let motion_channels = if setup.analytic && setup.motion {
            Some((
                add_channel(&mut writer, js_sid, "/analytic/joint_states", "protobuf")?,
                add_channel(&mut writer, js_sid, "/error/joint_states", "protobuf")?,
            ))
        } else {
            None
        };
        // Actuators: a channel per joint with one; each schema only where a joint uses it.
        let actuated: Vec<(usize, bool)> = model
            .joints
            .iter()
            .enumerate()
            .filter(|(j, _)| matches!(setup.scenario.actuators.get(*j), Some(Some(_))))
            .map(|(j, joint)| (j, !joint.kind.is_rotational()))
            .collect();
        let schema_for = |w: &mut mcap::Writer<BufWriter<File>>, linear: bool| {
            let wanted = actuated.iter().any(|&(_, l)| l == linear);
            let schema = if linear {
                messages::LinearActuator::get_schema()
            } else {
                messages::Actuator::get_schema()
            };
            wanted.then(|| add_derived(w, proto(schema))).transpose()
        };
        let rotary_sid = schema_for(&mut writer, false)?;
        let linear_sid = schema_for(&mut writer, true)?;
        let mut actuator = Vec::new();
        for &(j, linear) in &actuated {
            let sid = if linear { linear_sid } else { rotary_sid };
            actuator.push(ActuatorChannel {
                joint: j,
                channel: add_channel(
                    &mut writer,
                    sid.expect("a schema for every actuated joint's kind"),
                    &format!("/actuator/{}", model.joints[j].name),
                    "protobuf",
                )?,
                linear,
            });
        }
        if lagrange {
            let eff_sid = add_derived(&mut writer, proto(Efforts::get_schema()))?;
            lagrange_channels = Some((
                add_channel(&mut writer, eff_sid, "/analytic/lagrange", "protobuf")?,
                add_channel(&mut writer, eff_sid, "/error/lagrange", "protobuf")?,
            ));
        }
        let bounds = SceneBounds::of_run(model, setup.scenario);
        let arrows = ArrowScale::of_run(model, setup.scenario, &bounds);
        let mut refit = None;
        if setup.layout {
            let spec = crate::output::layout::LayoutSpec {
                model,
                scenario: setup.scenario,
                bounds,
                analytic: setup.analytic,
                lagrange,
                motion: motion_channels.is_some(),
                reaction_joint: setup
                    .reaction_joint
                    .unwrap_or_else(|| crate::output::layout::default_reaction_joint(model)),
            };
            let layout_file = crate::output::layout::layout_path(&path);
            let layout = crate::output::layout::layout(&spec);
            let text = serde_json::to_string_pretty(&layout).expect("a layout is JSON");
            std::fs::write(&layout_file, text + "\n").map_err(|e| {
                log_error(
                    &path,
                    format!("cannot write the layout {}: {e}", layout_file.display()),
                )
            })?;
            if setup
                .scenario
                .drives
                .iter()
                .any(|d| matches!(d, crate::drive::scenario::Drive::Effort { .. }))
            {
                refit = Some(Refit {
                    model: model.clone(),
                    file: layout_file,
                    layout,
                    made_for: bounds,
                    bounds,
                });
            }
        }
        let mut scene_entity = vec![None; model.links.len()];
        for l in setup
            .scenario
            .loads
            .iter()
            .map(|l| l.link)
            .chain(model.joints.iter().map(|j| j.child))
            .chain(setup.scenario.closures.iter().map(|c| c.child))
        {
            scene_entity[l] = Some(0);
        }
        let scene_links: Vec<usize> = (0..model.links.len())
            .filter(|&l| scene_entity[l].is_some())
            .collect();
        for (e, &l) in scene_links.iter().enumerate() {
            scene_entity[l] = Some(e);
        }
        let mut log = LogWriter {
            chunk_start: None,
            refit,
            writer,
            path: path.clone(),
            channels: Channels {
                tf,
                loads,
                labels,
                joint_states,
                wrench,
                analytic,
                error,
                lagrange: lagrange_channels,
                motion: motion_channels,
                impulse,
                actuator,
                closure,
            },
            sequence: 0,
            buf: Vec::with_capacity(4096),
            joints: model
                .joints
                .iter()
                .map(|j| (j.kind, j.axis, j.name.clone()))
                .collect(),
            link_names: model.links.iter().map(|l| l.name.clone()).collect(),
            joint_child: model.joints.iter().map(|j| j.child).collect(),
            closures: setup
                .scenario
                .closures
                .iter()
                .map(|c| (c.name.clone(), c.child, c.frame_in_child.translation.vector))
                .collect(),
            lagrange_joints: match (model.joint_index("joint_a"), model.joint_index("joint_b")) {
                (Some(a), Some(b)) if lagrange => Some((a, b)),
                _ => None,
            },
            root_is_world: model.links[0].name == "world",
            stride: setup.stride.max(1),
            display_stride: setup.display_stride.max(setup.stride.max(1)),
            messages: 0,
            scene_links,
            scene_entity,
            tf_msg: fm::FrameTransforms::default(),
            scene_msg: fm::SceneUpdate::default(),
            labels_msg: fm::SceneUpdate::default(),
            arrows,
            joints_msg: JointStates { joints: Vec::new() },
            warnings: Vec::new(),
        };
        // The robot's geometry, once, kept forever (a zero lifetime).
        let urdf_dir = Path::new(model.source.trim_end_matches(" (embedded)"))
            .parent()
            .map(|p| p.to_path_buf());
        // Mesh files: each package found once, each file read once.
        let mut mesh_resolver = crate::model::meshes::MeshResolver::new(
            crate::model::meshes::PackageRoots::from_env(setup.package_paths.to_vec()),
        );
        let mut mesh_store = crate::model::meshes::MeshStore::new();
        let mut entities = Vec::new();
        for link in &model.links {
            let mut e = fm::SceneEntity {
                timestamp: Some(stamp(0.0)),
                frame_id: link.name.clone(),
                id: format!("link/{}", link.name),
                frame_locked: true,
                ..Default::default()
            };
            for v in &link.visuals {
                let c = color(v.color.unwrap_or([0.7, 0.7, 0.7, 1.0]));
                let pose = Some(fpose(&v.origin));
                match &v.geometry {
                    Geometry::Box { size } => e.cubes.push(fm::CubePrimitive {
                        pose,
                        size: Some(fvec(size)),
                        color: Some(c),
                    }),
                    Geometry::Cylinder { radius, length } => {
                        e.cylinders.push(fm::CylinderPrimitive {
                            pose,
                            size: Some(fm::Vector3 {
                                x: 2.0 * radius,
                                y: 2.0 * radius,
                                z: *length,
                            }),
                            bottom_scale: 1.0,
                            top_scale: 1.0,
                            color: Some(c),
                        })
                    }
                    Geometry::Capsule { radius, length } => {
                        e.cylinders.push(fm::CylinderPrimitive {
                            pose,
                            size: Some(fm::Vector3 {
                                x: 2.0 * radius,
                                y: 2.0 * radius,
                                z: length + 2.0 * radius,
                            }),
                            bottom_scale: 1.0,
                            top_scale: 1.0,
                            color: Some(c),
                        })
                    }
                    Geometry::Sphere { radius } => e.spheres.push(fm::SpherePrimitive {
                        pose,
                        size: Some(fm::Vector3 {
                            x: 2.0 * radius,
                            y: 2.0 * radius,
                            z: 2.0 * radius,
                        }),
                        color: Some(c),
                    }),
                    Geometry::Mesh { filename, scale } => {
                        let not_drawn = |why: &str| {
                            format!(
                                "link \"{}\": mesh \"{filename}\" {why}; it is not drawn",
                                link.name
                            )
                        };
                        let Some(p) = mesh_resolver.resolve(filename, urdf_dir.as_deref()) else {
                            log.warnings.push(not_drawn("not found"));
                            continue;
                        };
                        let prim = |url, media_type, data| fm::ModelPrimitive {
                            pose,
                            scale: Some(fvec(scale)),
                            color: Some(c),
                            override_color: v.color.is_some(),
                            url,
                            media_type,
                            data,
                        };
                        if !setup.meshes {
                            let url = format!(
                                "file://{}",
                                p.canonicalize().unwrap_or(p.clone()).display()
                            );
                            e.models.push(prim(url, String::new(), Default::default()));
                            continue;
                        }
                        match mesh_store.load(&p) {
                            Ok(m) => {
                                e.models
                                    .push(prim(String::new(), m.media_type.to_string(), m.data))
                            }
                            Err(err) => log.warnings.push(not_drawn(&err.to_string())),
                        }
                    }
                }
            }
            entities.push(e);
        }
        let scene = fm::SceneUpdate {
            deletions: Vec::new(),
            entities,
        };
        log.write_proto(robot, 0.0, &scene)?;
        log.write_proto(
            description,
            0.0,
            &RobotDescription {
                data: model.urdf.clone(),
            },
        )?;
        // The file name of the URDF (an embedded one's label ends in " (embedded)").
        let urdf_name = Path::new(model.source.trim_end_matches(" (embedded)"))
            .file_name()
            .map(|f| f.to_string_lossy().to_string())
            .unwrap_or_else(|| format!("{}.urdf", model.name));
        log.writer
            .attach(&mcap::Attachment {
                log_time: 0,
                create_time: 0,
                name: urdf_name,
                media_type: "application/xml".into(),
                data: std::borrow::Cow::Borrowed(model.urdf.as_bytes()),
            })
            .map_err(|e| mcap_error(&path, e))?;
        for (name, map) in scenario_metadata(setup, &log.arrows) {
            log.writer
                .write_metadata(&mcap::records::Metadata {
                    name: name.into(),
                    metadata: map,
                })
                .map_err(|e| mcap_error(&path, e))?;
        }
        Ok(log)
    }
}

fn scenario_metadata(
    setup: &LogSetup,
    arrows: &ArrowScale,
) -> Vec<(&'static str, BTreeMap<String, String>)> {
    let (model, sc) = (setup.model, setup.scenario);
    let mut scenario = BTreeMap::new();
    scenario.insert("robot".into(), model.name.clone());
    scenario.insert("urdf".into(), model.source.clone());
    scenario.insert("dt".into(), format!("{}", sc.dt));
    scenario.insert("duration".into(), format!("{}", sc.duration));
    scenario.insert(
        "gravity".into(),
        format!("{} {} {}", sc.gravity.x, sc.gravity.y, sc.gravity.z),
    );
    scenario.insert("log_stride_steps".into(), format!("{}", setup.stride));
    scenario.insert(
        "display_stride_steps".into(),
        format!("{}", setup.display_stride.max(setup.stride)),
    );
    scenario.insert("compression".into(), setup.compression.name().into());
    let on_loops = crate::drive::closure::on_loops(model, &sc.closures);
    for (j, d) in sc.drives.iter().enumerate() {
        let name = &model.joints[j].name;
        let text = match d {
            Drive::Fixed => continue,
            Drive::Prescribed(law) => format!("motion q(t) = {}", law.text()),
            Drive::Effort { effort, q0, .. } if on_loops[j] => format!(
                "passive loop joint, following the closures (effort {}, start guess q0 = {q0})",
                effort.text()
            ),
            Drive::Effort { effort, q0, v0 } => {
                format!("effort {} from q0 = {q0}, v0 = {v0}", effort.text())
            }
        };
        scenario.insert(format!("joint.{name}"), text);
    }
    for c in &sc.closures {
        let v = |x: &nalgebra::Vector3<f64>| format!("({}, {}, {})", x.x, x.y, x.z);
        scenario.insert(
            format!("closure.{}", c.name),
            format!(
                "{} between link \"{}\" at {} and link \"{}\" at {} (frame origins in each link's frame), axis {}",
                c.kind.as_str(),
                model.links[c.parent].name,
                v(&c.frame_in_parent.translation.vector),
                model.links[c.child].name,
                v(&c.frame_in_child.translation.vector),
                v(&c.axis)
            ),
        );
    }
    for (k, l) in sc.loads.iter().enumerate() {
        let axes = match l.axes {
            LoadAxes::World => "world axes",
            LoadAxes::Link => "link axes",
        };
        let f: Vec<&str> = l.force.iter().map(|f| f.text()).collect();
        let m: Vec<&str> = l.torque.iter().map(|f| f.text()).collect();
        scenario.insert(
            format!("load.{}", k + 1),
            format!(
                "on link \"{}\" at ({}, {}, {}) in its frame: force ({}) N, torque ({}) N*m, {axes}",
                model.links[l.link].name,
                l.point.x,
                l.point.y,
                l.point.z,
                f.join(", "),
                m.join(", ")
            ),
        );
    }
    let mut program = BTreeMap::new();
    program.insert("name".into(), "kinetostat".into());
    program.insert("version".into(), env!("CARGO_PKG_VERSION").into());
    program.insert(
        "wrench_convention".into(),
        crate::dynamics::wrench::CONVENTION.into(),
    );
    let mut display = BTreeMap::new();
    display.insert("arrow_scale_m_per_N".into(), format!("{}", arrows.m_per_n));
    display.insert(
        "arrow_reference_force_N".into(),
        format!("{}", arrows.reference_force),
    );
    display.insert(
        "arrows".into(),
        "/loads: each external force (red) at its point, and each joint's reaction force on its child link at the joint; an arrow's length (shaft and head) is |F| times arrow_scale_m_per_N, which draws the larger of the robot's weight and its largest external load as long as half the robot's box diagonal. /labels: what each arrow is and its magnitude. Both are written every display_stride_steps steps (scenario metadata) and at the end, as one entity per link in that link's frame, locked to it, so an arrow moves with its link between two updates".into(),
    );
    display.insert(
        "links".into(),
        "/robot: the URDF's visuals at their own size (no display thickness is added)".into(),
    );
    vec![
        ("scenario", scenario),
        ("kinetostat", program),
        ("display", display),
    ]
}
