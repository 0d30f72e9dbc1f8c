//! The learned policy in the page: fetching its two ONNX graphs (Trunk copies them into
//! `dist/assets/policy/`), building the [`Policy`] from them, and the state the page keeps
//! of it while it loads, once it is ready, or after it failed.

use std::future::Future;
use std::rc::Rc;

use js_sys::{ArrayBuffer, Uint8Array};
use sward_policy::Policy;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_futures::JsFuture;
use web_sys::Response;

use crate::planning::{PolicyAccess, FALLBACK_PLANNER};

/// The encoder graph, relative to the page so the site works under any path.
pub const ENCODER_URL: &str = "assets/policy/encoder.onnx";
/// The decoder-step graph.
pub const DECODER_URL: &str = "assets/policy/decoder.onnx";

/// What the page knows of the learned policy.
#[derive(Debug, Clone)]
pub enum PolicyState {
    Loading,
    Loaded(Rc<Policy>),
    /// Why it could not be loaded, as a clause (no capital, no full stop).
    Failed(String),
}

/// [`PolicyState`] without its payload: what the controls show.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PolicyPhase {
    Loading,
    Loaded,
    Failed,
}

impl PolicyPhase {
    /// The value of the `data-policy` attribute that tests wait on.
    pub fn data_value(self) -> &'static str {
        match self {
            PolicyPhase::Loading => "loading",
            PolicyPhase::Loaded => "loaded",
            PolicyPhase::Failed => "failed",
        }
    }

    /// The planner select's label for `name`, with a hint where a learned planner cannot
    /// run as itself.
    pub fn planner_label(self, name: &str, learned: bool) -> String {
        match self {
            _ if !learned => name.to_string(),
            PolicyPhase::Loaded => name.to_string(),
            PolicyPhase::Loading => format!("{name} (loading…)"),
            // Short, so the select keeps its width; the paragraph under it says more.
            PolicyPhase::Failed => format!("{name} (unavailable)"),
        }
    }
}

impl PolicyState {
    pub fn phase(&self) -> PolicyPhase {
        match self {
            PolicyState::Loading => PolicyPhase::Loading,
            PolicyState::Loaded(_) => PolicyPhase::Loaded,
            PolicyState::Failed(_) => PolicyPhase::Failed,
        }
    }

    /// Why the policy could not be loaded, once that is known.
    pub fn failure(&self) -> Option<&str> {
        match self {
            PolicyState::Failed(reason) => Some(reason),
            PolicyState::Loading | PolicyState::Loaded(_) => None,
        }
    }

    /// The state as planning sees it.
    pub fn access(&self) -> PolicyAccess<'_> {
        match self {
            PolicyState::Loading => PolicyAccess::Loading,
            PolicyState::Loaded(policy) => PolicyAccess::Loaded(policy),
            PolicyState::Failed(_) => PolicyAccess::Failed,
        }
    }
}

/// The status-line sentence for a policy that failed to load.
pub fn failure_message(reason: &str) -> String {
    format!(
        "The learned policy could not be loaded ({reason}); the learned planners are unavailable, planning with {FALLBACK_PLANNER} instead"
    )
}

/// Fetches both graphs and builds the policy from them; any failure (network, HTTP
/// status, a malformed file, a broken I/O contract) is one line.
pub async fn load() -> Result<Policy, String> {
    // Both requests go out before either is awaited, so they download side by side.
    let (encoder, decoder) = (fetch_bytes(ENCODER_URL), fetch_bytes(DECODER_URL));
    let (encoder, decoder) = (encoder.await?, decoder.await?);
    Policy::from_onnx(&encoder, &decoder).map_err(|error| error.to_string())
}

/// The body of `url`, refused unless the server answers 2xx. The request goes out when
/// this is called, not when the future is first polled.
fn fetch_bytes(url: &'static str) -> impl Future<Output = Result<Vec<u8>, String>> {
    let request = web_sys::window()
        .map(|window| JsFuture::from(window.fetch_with_str(url)))
        .ok_or_else(|| format!("{url}: no window to fetch from"));
    async move {
        let failed = |what: &str, error: JsValue| format!("{url}: {what}: {}", describe(&error));
        let response: Response = request?
            .await
            .map_err(|e| failed("the request failed", e))?
            .dyn_into()
            .map_err(|e| failed("fetch gave no response", e))?;
        if !response.ok() {
            return Err(format!(
                "{url}: HTTP {} {}",
                response.status(),
                response.status_text()
            ));
        }
        let body = response
            .array_buffer()
            .map_err(|e| failed("the body cannot be read", e))?;
        let buffer: ArrayBuffer = JsFuture::from(body)
            .await
            .map_err(|e| failed("the body cannot be read", e))?
            .dyn_into()
            .map_err(|e| failed("the body is not binary", e))?;
        Ok(Uint8Array::new(&buffer).to_vec())
    }
}

/// A JavaScript error as text: its message where it has one.
fn describe(error: &JsValue) -> String {
    error
        .dyn_ref::<js_sys::Error>()
        .map(|e| String::from(e.message()))
        .or_else(|| error.as_string())
        .unwrap_or_else(|| format!("{error:?}"))
}
