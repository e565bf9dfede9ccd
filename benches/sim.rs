//! Simulator throughput: control ticks per second of the leg scenario (momentum controller on
//! FSR and encoder models, knee on a sinusoid, 1 kHz, 4 solver substeps).

use std::hint::black_box;

use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use zmp_sim::{SimConfig, Simulation, Waveform};

const STEPS: u64 = 1000;

fn leg() -> SimConfig {
    SimConfig {
        model: concat!(env!("CARGO_MANIFEST_DIR"), "/../models/leg.urdf").into(),
        substeps: 4,
        joints: [(
            "knee".to_string(),
            zmp_sim::JointConfig {
                servo: zmp_sim::ServoConfig {
                    reference: Some(Waveform::Sine {
                        offset: 0.0,
                        amplitude: 0.3,
                        frequency: 0.5,
                        phase: 0.0,
                    }),
                    ..zmp_sim::ServoConfig::default()
                },
                ..zmp_sim::JointConfig::default()
            },
        )]
        .into(),
        ..SimConfig::default()
    }
}

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim");
    group.throughput(Throughput::Elements(STEPS));
    group.sample_size(20);
    group.bench_function("leg_1000_ticks_4_substeps", |b| {
        b.iter_batched(
            || Simulation::new(leg()).expect("the leg scenario builds"),
            |mut sim| {
                for _ in 0..STEPS {
                    black_box(sim.step());
                }
                sim
            },
            BatchSize::PerIteration,
        );
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
