//! What the cost per follower-step owes to where the parents are: the criterion bench's
//! swarm (`layered_swarm(n, 10, 10, 7)`, RK4 at 1 ms, stage by stage, one thread) on
//! three DAGs of width 10 with the same levels:
//! - `random`: the bench's own graph ([`vtol_formation::layered`]): one parent in the
//!   level above, up to two more drawn from all nodes below (long-range edges);
//! - `near`: the same, the extra parents drawn from the last 100 nodes only;
//! - `local`: each follower's parent is the node above it, every other follower also has
//!   that node's right neighbour (no randomness).
//!
//! The three formations are stepped in turn, in batches, in one process, and the best
//! batch of each is reported: load on the machine then moves all three alike. A second
//! table gives this machine's streaming read and write bandwidth by buffer size, for
//! comparison with the formation's working set (about 1.8 kB per vehicle per step).
//!
//! Run: `cargo run --release -p vtol-formation --example locality -- 100 1000 10000`.

use std::time::Instant;

use vtol_formation::{Edge, Formation, Graph, layered_swarm};

const WIDTH: usize = 10;

/// The level-1 edge to the leader, or `None` above level 1.
fn first_level(i: usize) -> Option<Edge> {
    (i <= WIDTH).then(|| Edge::new(i, 0))
}

fn local_graph(followers: usize) -> Graph {
    let mut edges = Vec::new();
    for i in 1..=followers {
        if let Some(e) = first_level(i) {
            edges.push(e);
            continue;
        }
        let above = i - WIDTH;
        edges.push(Edge::new(i, above));
        if (i - 1) % WIDTH + 1 < WIDTH && i % 2 == 0 {
            edges.push(Edge::new(i, above + 1));
        }
    }
    Graph::new(followers, &edges).expect("a valid DAG")
}

fn near_graph(followers: usize, window: usize) -> Graph {
    // A 64-bit LCG: reproducible, no dependency.
    let mut state = 12345u64;
    let mut below = |m: usize| {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 33) as usize) % m
    };
    let mut edges = Vec::new();
    for i in 1..=followers {
        if let Some(e) = first_level(i) {
            edges.push(e);
            continue;
        }
        let level_first = (i - 1) / WIDTH * WIDTH + 1;
        let mut chosen = vec![level_first - WIDTH + below(WIDTH)];
        let lo = level_first.saturating_sub(window);
        for _ in 0..below(3) {
            let j = lo + below(level_first - lo);
            if !chosen.contains(&j) {
                chosen.push(j);
            }
        }
        edges.extend(chosen.into_iter().map(|j| Edge::new(i, j)));
    }
    Graph::new(followers, &edges).expect("a valid DAG")
}

fn formation(n: usize, graph: Option<Graph>) -> Formation<f64> {
    let mut cfg = layered_swarm(n, WIDTH, 10, 7).expect("valid layout");
    if let Some(g) = graph {
        cfg.graph = g;
        cfg.lambda = Default::default();
    }
    Formation::new(cfg).expect("valid formation")
}

/// Best-of-five streaming read (8 running sums) and write bandwidth over `bytes`, GB/s.
fn bandwidth(bytes: usize) -> (f64, f64) {
    let mut buf = vec![1.0f64; bytes / 8];
    let reps = (1 << 30) / bytes.max(1) + 1;
    let (mut read, mut write) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..5 {
        let start = Instant::now();
        for _ in 0..reps {
            let mut acc = [0.0f64; 8];
            for c in buf.chunks_exact(8) {
                for (a, x) in acc.iter_mut().zip(c) {
                    *a += x;
                }
            }
            std::hint::black_box(acc);
        }
        read = read.min(start.elapsed().as_secs_f64());
        let start = Instant::now();
        for r in 0..reps {
            buf.fill(r as f64);
            std::hint::black_box(&mut buf);
        }
        write = write.min(start.elapsed().as_secs_f64());
    }
    let gb = (bytes * reps) as f64 / 1e9;
    (gb / read, gb / write)
}

fn main() {
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.is_empty() {
        vec![100, 1000, 10_000]
    } else {
        sizes
    };
    println!("µs per follower-step, best of 12 batches each (stepped in turn)");
    println!("{:>7} {:>8} {:>8} {:>8}", "n", "random", "near", "local");
    for n in sizes {
        let mut fs = [
            formation(n, None),
            formation(n, Some(near_graph(n, 100))),
            formation(n, Some(local_graph(n))),
        ];
        let steps = (100_000 / n.max(1)).clamp(10, 2000);
        let mut best = [f64::INFINITY; 3];
        for round in 0..3 * 12 {
            let k = round % 3;
            let f = &mut fs[k];
            // Two steps to bring this formation's data back into the caches.
            for _ in 0..2 {
                f.step(1e-3).expect("step");
            }
            let start = Instant::now();
            for _ in 0..steps {
                f.step(1e-3).expect("step");
            }
            let per = start.elapsed().as_secs_f64() / (steps * n.max(1)) as f64 * 1e6;
            best[k] = best[k].min(per);
        }
        println!("{n:>7} {:>8.3} {:>8.3} {:>8.3}", best[0], best[1], best[2]);
    }
    println!("\nstreaming bandwidth, GB/s");
    println!("{:>9} {:>6} {:>6}", "buffer", "read", "write");
    for mib in [0.25, 2.0, 8.0, 32.0, 128.0] {
        let (r, w) = bandwidth((mib * 1048576.0) as usize);
        println!("{mib:>5} MiB {r:>6.1} {w:>6.1}");
    }
}
