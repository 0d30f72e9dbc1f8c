//! The fleet models' ONNX graphs, the encoder, the decoder step and the levels step, built
//! from the trainer's weights exactly as `sward_policy::fleet_contract` writes them down, with the
//! BFPRL exporter's builder (`crate::export::policy::Builder`).

use std::fs;
use std::path::Path;

use sward_policy::fleet_contract::{
    decoder, encoder, levels, FleetModel, Shape, CLIP, DYNAMIC_FEATURES, FILES,
    FLEET_CONTEXT_FEATURES, RMS_EPS, STATIC_FEATURES,
};
use tract_onnx::pb;

use crate::export::onnx::{int_attribute, ints_attribute, model_bytes, value_info, DataType};
use crate::export::policy::{Builder, Weights};
use crate::trainer::io;

/// A graph's exporter: the ONNX bytes of one of a model's graphs.
type GraphBytes = fn(&Weights, FleetModel) -> Result<Vec<u8>, String>;

/// Writes the model's three graphs into `dir`, under the contract's [`FILES`].
pub fn write(w: &Weights, model: FleetModel, dir: &Path) -> Result<(), String> {
    let graphs: [GraphBytes; 3] = [encoder_bytes, decoder_bytes, levels_bytes];
    for (file, bytes) in FILES.into_iter().zip(graphs) {
        let path = dir.join(file);
        fs::write(&path, bytes(w, model)?).map_err(|e| io(e, &path))?;
    }
    Ok(())
}

impl Builder<'_> {
    /// `x W + b` of the trainer's layer `name` (`name.weight`, `name.bias`).
    fn layer(&mut self, x: &str, name: &str, out: &str) -> String {
        self.linear(x, &format!("{name}.weight"), &format!("{name}.bias"), out)
    }

    /// `x W` of the trainer's bias-free layer `name`.
    fn layer_nobias(&mut self, x: &str, name: &str, out: &str) -> String {
        self.matmul(x, &format!("{name}.weight"), out)
    }

    fn add(&mut self, a: &str, b: &str, out: &str) -> String {
        self.g.op("Add", &[a, b], out, vec![])
    }

    /// RMS normalization over the last axis with gain `name.gain`.
    fn rms(&mut self, x: &str, name: &str, out: &str) -> String {
        let sq = self.g.op("Mul", &[x, x], &format!("{out}/square"), vec![]);
        let ms = self.g.op(
            "ReduceMean",
            &[&sq],
            &format!("{out}/mean"),
            vec![ints_attribute("axes", &[-1]), int_attribute("keepdims", 1)],
        );
        let eps = self.g.scalar("rms_eps", RMS_EPS);
        let ms = self.add(&ms, &eps, &format!("{out}/eps"));
        let root = self.g.op("Sqrt", &[&ms], &format!("{out}/root"), vec![]);
        let normed = self
            .g
            .op("Div", &[x, &root], &format!("{out}/normed"), vec![]);
        let gain = self.weight(&format!("{name}.gain"));
        self.g.op("Mul", &[&normed, &gain], out, vec![])
    }

    /// Unmasked multi-head attention of queries `[B, Q, d]` over keys and values
    /// `[B, K, d]` (already projected), the heads concatenated.
    fn attend(&mut self, q: &str, k: &str, v: &str, out: &str) -> String {
        let Shape { width, heads, .. } = self.w.shape;
        let q = self.split_heads(q, false, &format!("{out}/q_heads"));
        let k = self.split_heads(k, true, &format!("{out}/k_heads"));
        let v = self.split_heads(v, false, &format!("{out}/v_heads"));
        let dots = self
            .g
            .op("MatMul", &[&q, &k], &format!("{out}/dots"), vec![]);
        let scale = self
            .g
            .scalar("inv_sqrt_head_width", 1.0 / ((width / heads) as f32).sqrt());
        let scores = self
            .g
            .op("Mul", &[&dots, &scale], &format!("{out}/scores"), vec![]);
        let attn = self.g.op(
            "Softmax",
            &[&scores],
            &format!("{out}/weights"),
            vec![int_attribute("axis", -1)],
        );
        let heads_out = self
            .g
            .op("MatMul", &[&attn, &v], &format!("{out}/heads"), vec![]);
        self.merge_heads(&heads_out, out)
    }

    /// CAMP's feed-forward half of a pre-norm block: `x + FF(RMS(x))`.
    fn camp_feed_forward(&mut self, x: &str, p: &str, out: &str) -> String {
        let n = self.rms(x, &format!("{p}.norm2"), &format!("{out}/norm2"));
        let f = self.layer(&n, &format!("{p}.ff1"), &format!("{out}/ff1"));
        let f = self.g.op("Relu", &[&f], &format!("{out}/ff1/relu"), vec![]);
        let f = self.layer(&f, &format!("{p}.ff2"), &format!("{out}/ff2"));
        self.add(x, &f, out)
    }

    /// `[B, N, d]` keys of the encoder split into heads: `[B, h, N, d/h]`, or
    /// `[B, h, d/h, N]` for `keys_last`.
    fn node_heads(&mut self, x: &str, keys_last: bool, out: &str) -> String {
        let Shape { width, heads, .. } = self.w.shape;
        let shape = self.g.ints(
            "shape.node_heads",
            &[0, 0, heads as i64, (width / heads) as i64],
        );
        let split = self
            .g
            .op("Reshape", &[x, &shape], &format!("{out}/split"), vec![]);
        let perm: &[i64] = if keys_last {
            &[0, 2, 3, 1]
        } else {
            &[0, 2, 1, 3]
        };
        self.transpose(&split, perm, out)
    }

    /// The dynamic projection `name` (`[F, d]`) split into heads: `[h, d/h, F]`, or
    /// `[h, F, d/h]` for `features_first`.
    fn dynamic_heads(&mut self, name: &str, features_first: bool, out: &str) -> String {
        let Shape { width, heads, .. } = self.w.shape;
        let w = self.weight(&format!("{name}.weight"));
        let shape = self.g.ints(
            "shape.dynamic_heads",
            &[
                DYNAMIC_FEATURES as i64,
                heads as i64,
                (width / heads) as i64,
            ],
        );
        let split = self
            .g
            .op("Reshape", &[&w, &shape], &format!("{out}/split"), vec![]);
        let perm: &[i64] = if features_first {
            &[1, 0, 2]
        } else {
            &[1, 2, 0]
        };
        self.transpose(&split, perm, out)
    }

    /// The shared decoder head over agent queries `q` `[B, M, d]`.
    ///
    /// The contract's keys `K = keys + dyn D` are never formed per agent (`[B, M, N, d]`
    /// each): every product with them is split into the product with the encoder's keys
    /// (`[B, N, d]`, shared by the agents) plus the product of the dynamic features
    /// (`[B, M, N, 4]`) with the query projected through `D`, which is the same sum in
    /// another order, at a small share of the work.
    fn head(&mut self, q: &str) -> (String, String) {
        let Shape { width, heads, .. } = self.w.shape;
        let dh = width / heads;
        let mask = decoder::MASK;
        let dynamic_t = self.transpose(decoder::DYNAMIC, &[0, 1, 3, 2], "head/dynamic_t");

        // Glimpse queries, one per agent and head: [B, M, h, d/h].
        let gq = self.layer_nobias(q, "head.glimpse_q", "glimpse/q");
        let q_shape = self
            .g
            .ints("shape.agent_heads", &[0, 0, heads as i64, dh as i64]);
        let qh = self
            .g
            .op("Reshape", &[&gq, &q_shape], "glimpse/q_heads", vec![]);
        // Scores against the encoder's keys: [B, h, M, d/h] x [B, h, d/h, N].
        let q_by_head = self.transpose(&qh, &[0, 2, 1, 3], "glimpse/q_by_head");
        let keys = self.node_heads(encoder::GLIMPSE_KEYS, true, "glimpse/keys");
        let dots = self
            .g
            .op("MatMul", &[&q_by_head, &keys], "glimpse/dots_keys", vec![]);
        let dots = self.transpose(&dots, &[0, 2, 1, 3], "glimpse/dots_static");
        // Scores against the dynamic part: (q_i D_i^T) [B, M, h, 4] x dyn^T [B, M, 4, N].
        let dk = self.dynamic_heads("head.dynamic_gk", false, "glimpse/dynamic_keys");
        let q_rows = self.unsqueeze(&qh, &[3], "glimpse/q_rows");
        let projected = self
            .g
            .op("MatMul", &[&q_rows, &dk], "glimpse/q_dynamic_rows", vec![]);
        let projected = self.squeeze(&projected, &[3], "glimpse/q_dynamic");
        let dots_dyn = self.g.op(
            "MatMul",
            &[&projected, &dynamic_t],
            "glimpse/dots_dynamic",
            vec![],
        );
        let dots = self.add(&dots, &dots_dyn, "glimpse/dots");
        let scale = self
            .g
            .scalar("inv_sqrt_head_width", 1.0 / (dh as f32).sqrt());
        let scores = self.g.op("Mul", &[&dots, &scale], "glimpse/scores", vec![]);
        let head_mask = self.unsqueeze(mask, &[2], "glimpse/mask");
        let scores = self.masked(&head_mask, &scores, "glimpse/masked");
        let attn = self.g.op(
            "Softmax",
            &[&scores],
            "glimpse/weights",
            vec![int_attribute("axis", -1)],
        );
        // Values: the encoder's, [B, h, M, N] x [B, h, N, d/h], plus the dynamic part,
        // (attn dyn) [B, M, h, 4] through D_i [h, 4, d/h].
        let attn_by_head = self.transpose(&attn, &[0, 2, 1, 3], "glimpse/weights_by_head");
        let values = self.node_heads(encoder::GLIMPSE_VALUES, false, "glimpse/values");
        let read = self.g.op(
            "MatMul",
            &[&attn_by_head, &values],
            "glimpse/read_values",
            vec![],
        );
        let read = self.transpose(&read, &[0, 2, 1, 3], "glimpse/read_static");
        let pooled = self.g.op(
            "MatMul",
            &[&attn, decoder::DYNAMIC],
            "glimpse/pooled_dynamic",
            vec![],
        );
        let pooled = self.unsqueeze(&pooled, &[3], "glimpse/pooled_rows");
        let dv = self.dynamic_heads("head.dynamic_gv", true, "glimpse/dynamic_values");
        let read_dyn = self.g.op(
            "MatMul",
            &[&pooled, &dv],
            "glimpse/read_dynamic_rows",
            vec![],
        );
        let read_dyn = self.squeeze(&read_dyn, &[3], "glimpse/read_dynamic");
        let heads_out = self.add(&read, &read_dyn, "glimpse/heads");
        let concat_shape = self.g.ints("shape.agent_rows", &[0, 0, width as i64]);
        let concat = self.g.op(
            "Reshape",
            &[&heads_out, &concat_shape],
            "glimpse/concat",
            vec![],
        );
        let g = self.layer_nobias(&concat, "head.glimpse_o", "glimpse");

        // Pointer: P K_p^T [B, M, d] x [B, d, N], plus dyn [B, M, N, 4] x (P D^T) [B, M, 4, 1].
        let pq = self.layer_nobias(&g, "head.pointer_q", "pointer/q");
        let keys_t = self.transpose(encoder::POINTER_KEYS, &[0, 2, 1], "pointer/keys_t");
        let dots = self
            .g
            .op("MatMul", &[&pq, &keys_t], "pointer/dots_static", vec![]);
        let dpk = self.weight("head.dynamic_pk.weight");
        let dpk_t = self.transpose(&dpk, &[1, 0], "pointer/dynamic_t");
        let pd = self
            .g
            .op("MatMul", &[&pq, &dpk_t], "pointer/q_dynamic", vec![]);
        let pd = self.unsqueeze(&pd, &[-1], "pointer/q_dynamic_column");
        let dots_dyn = self.g.op(
            "MatMul",
            &[decoder::DYNAMIC, &pd],
            "pointer/dots_dynamic_column",
            vec![],
        );
        let dots_dyn = self.squeeze(&dots_dyn, &[-1], "pointer/dots_dynamic");
        let dots = self.add(&dots, &dots_dyn, "pointer/dots");
        let scale = self.g.scalar("inv_sqrt_width", 1.0 / (width as f32).sqrt());
        let scaled = self.g.op("Mul", &[&dots, &scale], "pointer/scaled", vec![]);
        let squashed = self.g.op("Tanh", &[&scaled], "pointer/tanh", vec![]);
        let clip = self.g.scalar("clip", CLIP);
        let logits = self
            .g
            .op("Mul", &[&squashed, &clip], "pointer/logits", vec![]);
        let logits = self.masked(mask, &logits, "pointer/masked");
        let node = self.g.op(
            "LogSoftmax",
            &[&logits],
            decoder::NODE_LOG_PROBS,
            vec![int_attribute("axis", -1)],
        );

        // The amount head's query; its levels are the levels step's, at the chosen node.
        let amount = self.layer(&g, "head.amount_g", decoder::AMOUNT_QUERY);
        (node, amount)
    }
}

fn float(name: &str, dims: &[&str]) -> pb::ValueInfoProto {
    value_info(name, DataType::Float, dims)
}

/// The encoder graph's ONNX bytes.
pub fn encoder_bytes(w: &Weights, model: FleetModel) -> Result<Vec<u8>, String> {
    let mut b = Builder::new(w);
    let d = w.shape.width.to_string();
    let a = w.shape.amount_hidden.to_string();
    let mut inputs = vec![float(
        encoder::STATIC,
        &["B", "N", &STATIC_FEATURES.to_string()],
    )];
    let mut outputs = vec![
        float(encoder::NODE_EMBEDDINGS, &["B", "N", &d]),
        float(encoder::GLIMPSE_KEYS, &["B", "N", &d]),
        float(encoder::GLIMPSE_VALUES, &["B", "N", &d]),
        float(encoder::POINTER_KEYS, &["B", "N", &d]),
        float(encoder::AMOUNT_KEYS, &["B", "N", &a]),
    ];
    let nodes = if model.agent_tokens {
        inputs.push(float(encoder::AGENT_CODES, &["B", "M", &d]));
        outputs.push(float(encoder::AGENT_EMBEDDINGS, &["B", "M", &d]));
        let mut agents = b.layer(encoder::AGENT_CODES, "agent", "agent/embed");
        let mut nodes = b.layer_nobias(encoder::STATIC, "embed", "embed");
        for l in 0..w.shape.layers {
            let p = format!("layers.{l}");
            let o = |s: &str| format!("layers.{l}/{s}");
            let na = b.rms(&agents, &format!("{p}.norm1"), &o("agents/norm1"));
            let nn = b.rms(&nodes, &format!("{p}.norm1"), &o("nodes/norm1"));
            let tokens = b.g.op(
                "Concat",
                &[&na, &nn],
                &o("tokens"),
                vec![int_attribute("axis", 1)],
            );
            let k = b.layer_nobias(&tokens, &format!("{p}.wk"), &o("k"));
            let v = b.layer_nobias(&tokens, &format!("{p}.wv"), &o("v"));
            let mut streams = Vec::new();
            for (x, n, tag) in [(&agents, &na, "agents"), (&nodes, &nn, "nodes")] {
                let q = b.layer_nobias(n, &format!("{p}.wq"), &o(&format!("{tag}/q")));
                let att = b.attend(&q, &k, &v, &o(&format!("{tag}/attention")));
                let att = b.layer(&att, &format!("{p}.wo"), &o(&format!("{tag}/out")));
                let x = b.add(x, &att, &o(&format!("{tag}/residual1")));
                streams.push(b.camp_feed_forward(&x, &p, &o(&format!("{tag}/residual2"))));
            }
            nodes = streams.pop().unwrap_or_default();
            agents = streams.pop().unwrap_or_default();
        }
        let agents = b.rms(&agents, "out_norm", "agents/out_norm");
        b.g.op("Identity", &[&agents], encoder::AGENT_EMBEDDINGS, vec![]);
        b.rms(&nodes, "out_norm", "nodes/out_norm")
    } else {
        let h = b.layer(encoder::STATIC, "embed", "embed");
        let first = b.g.ints("slice.first", &[0]);
        let second = b.g.ints("slice.second", &[1]);
        let end = b.g.ints("slice.end", &[i64::MAX]);
        let axis = b.g.ints("slice.axis", &[1]);
        let h0 =
            b.g.op("Slice", &[&h, &first, &second, &axis], "landing", vec![]);
        let regions =
            b.g.op("Slice", &[&h, &second, &end, &axis], "regions", vec![]);
        let land = b.layer(&h0, "land", "landing/embed");
        let pair = b.layer(&regions, "pair", "regions/pair");
        let pair_land = b.layer_nobias(&h0, "pair_land", "regions/pair_landing");
        let paired = b.add(&pair, &pair_land, "regions/paired");
        let mut x = b.g.op(
            "Concat",
            &[&land, &paired],
            "paired",
            vec![int_attribute("axis", 1)],
        );
        for l in 0..w.shape.layers {
            x = b.encoder_layer(&x, l);
        }
        x
    };
    b.g.op("Identity", &[&nodes], encoder::NODE_EMBEDDINGS, vec![]);
    b.layer_nobias(&nodes, "head.glimpse_k", encoder::GLIMPSE_KEYS);
    b.layer_nobias(&nodes, "head.glimpse_v", encoder::GLIMPSE_VALUES);
    b.layer_nobias(&nodes, "head.pointer_k", encoder::POINTER_KEYS);
    b.layer_nobias(&nodes, "head.amount_n", encoder::AMOUNT_KEYS);
    let graph = b.finish(&format!("sward-{}-encoder", model.name), inputs, outputs)?;
    Ok(model_bytes(graph))
}

/// The decoder step graph's ONNX bytes.
pub fn decoder_bytes(w: &Weights, model: FleetModel) -> Result<Vec<u8>, String> {
    let mut b = Builder::new(w);
    let d = w.shape.width.to_string();
    let a = w.shape.amount_hidden.to_string();
    let mut inputs = vec![
        float(encoder::NODE_EMBEDDINGS, &["B", "N", &d]),
        float(encoder::GLIMPSE_KEYS, &["B", "N", &d]),
        float(encoder::GLIMPSE_VALUES, &["B", "N", &d]),
        float(encoder::POINTER_KEYS, &["B", "N", &d]),
        float(encoder::AMOUNT_KEYS, &["B", "N", &a]),
    ];
    if model.agent_tokens {
        inputs.push(float(encoder::AGENT_EMBEDDINGS, &["B", "M", &d]));
    }
    inputs.extend([
        float(
            decoder::DYNAMIC,
            &["B", "M", "N", &DYNAMIC_FEATURES.to_string()],
        ),
        float(
            decoder::CONTEXT,
            &["B", "M", &FLEET_CONTEXT_FEATURES.to_string()],
        ),
        float(decoder::LAST, &["B", "M", "N"]),
        value_info(decoder::MASK, DataType::Bool, &["B", "M", "N"]),
    ]);
    // The agent's current node: last · E, [B, M, N] x [B, N, d].
    let current = b.g.op(
        "MatMul",
        &[decoder::LAST, encoder::NODE_EMBEDDINGS],
        "query/current",
        vec![],
    );
    let cur = b.layer_nobias(&current, "query.cur", "query/cur");
    let own = b.layer(decoder::CONTEXT, "query.own", "query/own");
    let q = b.add(&cur, &own, "query/cur_own");
    let q = if model.agent_tokens {
        let agent = b.layer_nobias(encoder::AGENT_EMBEDDINGS, "query.agent", "query/agent");
        let q0 = b.add(&q, &agent, "query/q0");
        // Communication: one pre-norm block of attention across the agents.
        let p = "communication";
        let n = b.rms(&q0, &format!("{p}.norm1"), "communication/norm1");
        let cq = b.layer_nobias(&n, &format!("{p}.wq"), "communication/q");
        let ck = b.layer_nobias(&n, &format!("{p}.wk"), "communication/k");
        let cv = b.layer_nobias(&n, &format!("{p}.wv"), "communication/v");
        let att = b.attend(&cq, &ck, &cv, "communication/attention");
        let att = b.layer(&att, &format!("{p}.wo"), "communication/out");
        let q1 = b.add(&q0, &att, "communication/residual1");
        b.camp_feed_forward(&q1, p, "communication/residual2")
    } else {
        // The communication embedding: the fleet's pooled state.
        let fleet = b.layer_nobias(decoder::CONTEXT, "query.fleet", "query/fleet");
        let pooled = b.g.op(
            "ReduceMean",
            &[&fleet],
            "query/fleet_mean",
            vec![ints_attribute("axes", &[1]), int_attribute("keepdims", 1)],
        );
        b.add(&q, &pooled, "query")
    };
    b.head(&q);
    let outputs = vec![
        float(decoder::NODE_LOG_PROBS, &["B", "M", "N"]),
        float(decoder::AMOUNT_QUERY, &["B", "M", &a]),
    ];
    let graph = b.finish(
        &format!("sward-{}-decoder-step", model.name),
        inputs,
        outputs,
    )?;
    Ok(model_bytes(graph))
}

/// The levels-step graph's ONNX bytes: the amount head at each agent's chosen node,
/// `relu(amount_query + (amount_keys + dyn D_a)_j) W_ao + b_ao`, the node's rows read
/// out by the one-hot `chosen` (`[B, M, N] x [B, N, A]`, and `[B, M, 1, N] x
/// [B, M, N, 4]` for its dynamic features).
pub fn levels_bytes(w: &Weights, model: FleetModel) -> Result<Vec<u8>, String> {
    let mut b = Builder::new(w);
    let a = w.shape.amount_hidden.to_string();
    let k = w.shape.levels.to_string();
    let inputs = vec![
        float(decoder::AMOUNT_QUERY, &["B", "M", &a]),
        float(encoder::AMOUNT_KEYS, &["B", "N", &a]),
        float(
            decoder::DYNAMIC,
            &["B", "M", "N", &DYNAMIC_FEATURES.to_string()],
        ),
        float(levels::CHOSEN, &["B", "M", "N"]),
    ];
    let keys = b.g.op(
        "MatMul",
        &[levels::CHOSEN, encoder::AMOUNT_KEYS],
        "levels/keys_at",
        vec![],
    );
    let chosen_row = b.unsqueeze(levels::CHOSEN, &[2], "levels/chosen_row");
    let dynamic = b.g.op(
        "MatMul",
        &[&chosen_row, decoder::DYNAMIC],
        "levels/dynamic_at_row",
        vec![],
    );
    let dynamic = b.squeeze(&dynamic, &[2], "levels/dynamic_at");
    let dynamic = b.layer_nobias(&dynamic, "head.dynamic_a", "levels/dynamic");
    let pre = b.add(decoder::AMOUNT_QUERY, &keys, "levels/pre_static");
    let pre = b.add(&pre, &dynamic, "levels/pre");
    let hidden = b.g.op("Relu", &[&pre], "levels/hidden", vec![]);
    let logits = b.layer(&hidden, "head.amount_o", "levels/logits");
    b.g.op(
        "LogSoftmax",
        &[&logits],
        levels::LEVEL_LOG_PROBS,
        vec![int_attribute("axis", -1)],
    );
    let outputs = vec![float(levels::LEVEL_LOG_PROBS, &["B", "M", &k])];
    let graph = b.finish(
        &format!("sward-{}-levels-step", model.name),
        inputs,
        outputs,
    )?;
    Ok(model_bytes(graph))
}
