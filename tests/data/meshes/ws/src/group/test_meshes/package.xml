<?xml version="1.0"?>
<package format="3">
  <name>test_meshes</name>
  <version>0.0.0</version>
  <description>Meshes for kinetostat's tests (tests/meshes.rs).</description>
  <maintainer email="nobody@example.com">kinetostat</maintainer>
  <license>MIT</license>
</package>
