//! Saving text or bytes as a file from the browser: a `Blob`, an object URL and a
//! temporary `<a download>` that is clicked and removed, and whose URL is revoked a
//! moment later; and the missions' zips saved so, with the page's word on it.

use leptos::prelude::*;
use wasm_bindgen::closure::Closure;
use wasm_bindgen::{JsCast, JsValue};
use web_sys::{Blob, BlobPropertyBag, HtmlAnchorElement, Url};

use crate::state::missions::{MissionsZip, ZIP_MEDIA_TYPE};
use crate::ui::workbench::{StatusLine, Workbench};

/// Offers `text` to the user as a download named `file_name`.
pub fn download_text(file_name: &str, text: &str, media_type: &str) -> Result<(), String> {
    download_bytes(file_name, text.as_bytes(), media_type)
}

/// Offers `bytes` to the user as a download named `file_name`.
pub fn download_bytes(file_name: &str, bytes: &[u8], media_type: &str) -> Result<(), String> {
    let failed = |what: &'static str| {
        move |error: JsValue| match error.as_string() {
            Some(detail) => format!("Download failed: {what}: {detail}"),
            None => format!("Download failed: {what}: {error:?}"),
        }
    };
    let window = web_sys::window().ok_or("Download failed: no window")?;
    let document = window.document().ok_or("Download failed: no document")?;
    let body = document
        .body()
        .ok_or("Download failed: the page has no body")?;

    let parts = js_sys::Array::of1(&js_sys::Uint8Array::from(bytes));
    let options = BlobPropertyBag::new();
    options.set_type(media_type);
    let blob = Blob::new_with_u8_array_sequence_and_options(&parts, &options)
        .map_err(failed("cannot make a blob"))?;
    let url = Url::create_object_url_with_blob(&blob).map_err(failed("cannot make a URL"))?;

    let clicked = document
        .create_element("a")
        .map_err(failed("cannot make a link"))
        .and_then(|element| {
            element
                .dyn_into::<HtmlAnchorElement>()
                .map_err(|_| "Download failed: the link is not an anchor".to_string())
        })
        .and_then(|anchor| {
            anchor.set_href(&url);
            anchor.set_download(file_name);
            anchor.set_hidden(true);
            body.append_child(&anchor)
                .map_err(failed("cannot add the link"))?;
            anchor.click();
            anchor.remove();
            Ok(())
        });
    release_later(&window, url);
    clicked
}

/// How long the object URL outlives the click: some browsers read the blob only after
/// the click handler returns.
const URL_LIFETIME_MS: i32 = 1_000;

/// Revokes `url` after [`URL_LIFETIME_MS`], or now if no timer can be set.
fn release_later(window: &web_sys::Window, url: String) {
    let revoke_url = url.clone();
    let revoke = Closure::once_into_js(move || {
        // Revoking only fails for a malformed URL, which this one is not.
        let _ = Url::revoke_object_url(&revoke_url);
    });
    let scheduled = window.set_timeout_with_callback_and_timeout_and_arguments_0(
        revoke.unchecked_ref(),
        URL_LIFETIME_MS,
    );
    if scheduled.is_err() {
        let _ = Url::revoke_object_url(&url);
    }
}

/// Saves the missions `zipped` (or says why there are none), noting the bytes saved in
/// `saved_bytes` for the page's button, and says so on the status line.
pub fn save_missions(
    wb: Workbench,
    zipped: Result<MissionsZip, String>,
    saved_bytes: RwSignal<Option<usize>>,
) {
    let outcome = zipped.and_then(|zipped| {
        download_bytes(&zipped.file_name, &zipped.bytes, ZIP_MEDIA_TYPE)?;
        Ok(zipped)
    });
    match outcome {
        Ok(zipped) => {
            saved_bytes.set(Some(zipped.bytes.len()));
            wb.say(StatusLine::info(zipped.saved_message()));
        }
        Err(error) => wb.say(StatusLine::error(error)),
    }
}
