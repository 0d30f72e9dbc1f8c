//! Small builders for ONNX protobuf messages (`tract_onnx::pb`, prost): value infos with
//! symbolic dimensions, initializers, nodes, attributes, a graph builder, and the model
//! wrapper.

use std::collections::BTreeSet;

use prost::Message;
use sward_policy::contract::{IR_VERSION, OPSET};
use tract_onnx::pb;

pub use pb::tensor_proto::DataType;

/// A dimension: a number, or a symbol such as `B` or `N`.
fn dimension(d: &str) -> pb::tensor_shape_proto::Dimension {
    use pb::tensor_shape_proto::dimension::Value;
    let value = match d.parse::<i64>() {
        Ok(n) => Value::DimValue(n),
        Err(_) => Value::DimParam(d.to_string()),
    };
    pb::tensor_shape_proto::Dimension {
        denotation: String::new(),
        value: Some(value),
    }
}

/// A graph input or output of element type `elem` and shape `dims`.
pub fn value_info(name: &str, elem: DataType, dims: &[&str]) -> pb::ValueInfoProto {
    pb::ValueInfoProto {
        name: name.to_string(),
        r#type: Some(pb::TypeProto {
            denotation: String::new(),
            value: Some(pb::type_proto::Value::TensorType(pb::type_proto::Tensor {
                elem_type: elem as i32,
                shape: Some(pb::TensorShapeProto {
                    dim: dims.iter().map(|d| dimension(d)).collect(),
                }),
            })),
        }),
        doc_string: String::new(),
    }
}

/// An f32 initializer.
pub fn f32_tensor(name: &str, dims: &[usize], data: &[f32]) -> pb::TensorProto {
    pb::TensorProto {
        name: name.to_string(),
        dims: dims.iter().map(|&d| d as i64).collect(),
        data_type: DataType::Float as i32,
        float_data: data.to_vec(),
        ..Default::default()
    }
}

/// An i64 initializer (axes, shapes).
pub fn i64_tensor(name: &str, dims: &[usize], data: &[i64]) -> pb::TensorProto {
    pb::TensorProto {
        name: name.to_string(),
        dims: dims.iter().map(|&d| d as i64).collect(),
        data_type: DataType::Int64 as i32,
        int64_data: data.to_vec(),
        ..Default::default()
    }
}

/// An integer attribute.
pub fn int_attribute(name: &str, value: i64) -> pb::AttributeProto {
    pb::AttributeProto {
        name: name.to_string(),
        r#type: pb::attribute_proto::AttributeType::Int as i32,
        i: value,
        ..Default::default()
    }
}

/// An integer-list attribute (`perm`, `axes` of the ops that take them as attributes).
pub fn ints_attribute(name: &str, values: &[i64]) -> pb::AttributeProto {
    pb::AttributeProto {
        name: name.to_string(),
        r#type: pb::attribute_proto::AttributeType::Ints as i32,
        ints: values.to_vec(),
        ..Default::default()
    }
}

/// A node of the default domain, named after its first output.
pub fn node(
    op: &str,
    inputs: &[&str],
    outputs: &[&str],
    attributes: Vec<pb::AttributeProto>,
) -> pb::NodeProto {
    pb::NodeProto {
        input: inputs.iter().map(|s| s.to_string()).collect(),
        output: outputs.iter().map(|s| s.to_string()).collect(),
        name: outputs.first().map_or_else(String::new, |s| s.to_string()),
        op_type: op.to_string(),
        attribute: attributes,
        ..Default::default()
    }
}

/// A graph under construction: its nodes, in topological order as added, and its
/// initializers, each added once however often it is used; `names` holds every name
/// produced so far (initializers and node outputs).
#[derive(Debug, Default)]
pub struct GraphBuilder {
    nodes: Vec<pb::NodeProto>,
    initializers: Vec<pb::TensorProto>,
    names: BTreeSet<String>,
}

impl GraphBuilder {
    /// Adds `tensor` unless an initializer of its name is there already; returns its name.
    pub fn initializer(&mut self, tensor: pb::TensorProto) -> String {
        let name = tensor.name.clone();
        if self.names.insert(name.clone()) {
            self.initializers.push(tensor);
        }
        name
    }

    /// A scalar f32 constant.
    pub fn scalar(&mut self, name: &str, value: f32) -> String {
        self.initializer(f32_tensor(name, &[], &[value]))
    }

    /// A 1-D i64 constant (axes, shapes).
    pub fn ints(&mut self, name: &str, values: &[i64]) -> String {
        self.initializer(i64_tensor(name, &[values.len()], values))
    }

    /// Appends a node with a single output `output`; returns `output`.
    pub fn op(
        &mut self,
        op: &str,
        inputs: &[&str],
        output: &str,
        attributes: Vec<pb::AttributeProto>,
    ) -> String {
        // ONNX graphs are in SSA form: a name is produced once.
        let fresh = self.names.insert(output.to_string());
        debug_assert!(fresh, "{output} is produced twice");
        self.nodes.push(node(op, inputs, &[output], attributes));
        output.to_string()
    }

    /// The finished graph with its declared inputs and outputs.
    pub fn finish(
        self,
        name: &str,
        input: Vec<pb::ValueInfoProto>,
        output: Vec<pb::ValueInfoProto>,
    ) -> pb::GraphProto {
        debug_assert!(
            input.iter().all(|i| !self.names.contains(&i.name)),
            "a graph input shares its name with a node output or an initializer"
        );
        pb::GraphProto {
            name: name.to_string(),
            node: self.nodes,
            initializer: self.initializers,
            input,
            output,
            ..Default::default()
        }
    }
}

/// A model of the contract's opset and IR version around `graph`, as bytes.
pub fn model_bytes(graph: pb::GraphProto) -> Vec<u8> {
    pb::ModelProto {
        ir_version: IR_VERSION,
        opset_import: vec![pb::OperatorSetIdProto {
            domain: String::new(),
            version: OPSET,
        }],
        producer_name: "sward-train".to_string(),
        producer_version: env!("CARGO_PKG_VERSION").to_string(),
        graph: Some(graph),
        ..Default::default()
    }
    .encode_to_vec()
}
