//! Nested instancing, three levels of groups (leaves in branches in trees in
//! a grove of 900 trees): flattened into one instance level vs forwarded
//! into a group's own BVH. Prints the memory of each (instance records and
//! group tables) and measures primary rays per second on both backends.

use std::path::Path;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rootray::accel::{self, Backend};
use rootray::world::GeometryKind;

fn scene_text(nesting: &str) -> String {
    format!(
        r#"
        camera {{ position 0 12 40; look-at 0 0 0; fov 45 }}
        object "leaf" {{ sphere {{ radius 0.2 }} }}
        object "branch" nesting="{nesting}" {{
            box {{ min -0.04 -0.04 0; max 0.04 0.04 0.9 }}
            instance "leaf" {{ translate 0 0 0.9 }}
            instance "leaf" {{ translate 0.15 0.1 0.6 }}
            instance "leaf" {{ translate -0.15 0.05 0.45 }}
            instance "leaf" {{ translate 0.1 -0.1 0.3 }}
            instance "leaf" {{ translate -0.1 0.12 0.75 }}
        }}
        object "tree" nesting="{nesting}" {{
            box {{ min -0.08 0 -0.08; max 0.08 1.6 0.08 }}
            instance "branch" {{ rotate-x -50; translate 0 1.2 0 }}
            instance "branch" {{ rotate-x -50; rotate-y 45; translate 0 1.25 0 }}
            instance "branch" {{ rotate-x -50; rotate-y 90; translate 0 1.3 0 }}
            instance "branch" {{ rotate-x -50; rotate-y 135; translate 0 1.1 0 }}
            instance "branch" {{ rotate-x -50; rotate-y 180; translate 0 1.15 0 }}
            instance "branch" {{ rotate-x -50; rotate-y 225; translate 0 1.35 0 }}
            instance "branch" {{ rotate-x -50; rotate-y 270; translate 0 1.4 0 }}
            instance "branch" {{ rotate-x -50; rotate-y 315; translate 0 1.2 0 }}
        }}
        object "grove" nesting="{nesting}" {{
            instance-array "tree" {{ count 30 1 30; spacing 1.5 1 1.5; origin -22 0 -22; jitter 0.2; random-rotate-y #true; seed 5 }}
        }}
        instance "grove"
        "#
    )
}

/// Instance records of the world plus those held inside group shapes.
fn instance_bytes(world: &rootray::world::World) -> usize {
    let groups: usize = world
        .prototypes
        .iter()
        .flat_map(|p| &p.geometries)
        .map(|g| match &g.kind {
            GeometryKind::Shape(s) if s.kind() == "group" => s.memory_bytes(),
            _ => 0,
        })
        .sum();
    world.instances.memory_bytes() + groups
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("nested-instancing");
    for nesting in ["flatten", "forward"] {
        let scene = rootray::scene::format::load_str(&scene_text(nesting), Path::new("forest.kdl"))
            .unwrap();
        println!(
            "{nesting}: {} top-level instances, {} bytes of instance records",
            scene.world.instances.len(),
            instance_bytes(&scene.world)
        );
        let frame = scene.camera.frame(128, 96).unwrap();
        let rays: Vec<_> = (0..96)
            .flat_map(|y| (0..128).map(move |x| (x, y)))
            .map(|(x, y)| frame.ray(x as f64 + 0.5, y as f64 + 0.5))
            .collect();
        g.throughput(Throughput::Elements(rays.len() as u64));
        for &backend in Backend::available() {
            let accel = accel::build(scene.world.clone(), backend).unwrap();
            g.bench_function(format!("{nesting}/{backend}"), |b| {
                b.iter(|| {
                    rays.iter()
                        .filter(|r| accel.intersect(r, 0.0, f64::INFINITY).is_some())
                        .count()
                })
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(15).measurement_time(std::time::Duration::from_secs(3));
    targets = bench
}
criterion_main!(benches);
