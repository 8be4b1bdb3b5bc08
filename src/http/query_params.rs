//! Unknown query parameters are refused (400 `unknown_parameter` naming the parameter) on every API route,
//! so a misspelt filter (`?from=` where the route takes none) is not silently ignored. What each route
//! takes is read from the OpenAPI document the router is built with, so the rule cannot drift from the
//! documented parameters.

use super::error::ApiError;
use axum::extract::{MatchedPath, Request, State};
use axum::http::Method;
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use std::collections::HashMap;
use std::sync::Arc;
use utoipa::openapi::RefOr;
use utoipa::openapi::path::{Operation, ParameterIn};

/// The query parameters of each documented operation, by method and route template.
#[derive(Debug, Default)]
pub struct KnownParams {
    by_route: HashMap<(Method, String), Vec<String>>,
}

impl KnownParams {
    pub fn from_openapi(doc: &utoipa::openapi::OpenApi) -> Self {
        let mut by_route = HashMap::new();
        for (path, item) in &doc.paths.paths {
            for (method, op) in [
                (Method::GET, &item.get),
                (Method::PUT, &item.put),
                (Method::POST, &item.post),
                (Method::PATCH, &item.patch),
                (Method::DELETE, &item.delete),
            ] {
                if let Some(op) = op {
                    by_route.insert((method, path.clone()), query_names(op));
                }
            }
        }
        Self { by_route }
    }

    /// The first parameter of `query` that the operation does not take, with the ones it takes; `None`
    /// for an undocumented route (it is not this rule's to judge).
    fn unknown(&self, method: &Method, route: &str, query: &str) -> Option<(String, String)> {
        let takes = self.by_route.get(&(method.clone(), route.to_owned()))?;
        form_urlencoded::parse(query.as_bytes())
            .map(|(name, _)| name)
            .find(|name| !takes.iter().any(|t| t == name))
            .map(|name| (name.into_owned(), takes.join(", ")))
    }
}

fn query_names(op: &Operation) -> Vec<String> {
    op.parameters
        .iter()
        .flatten()
        .filter_map(|p| match p {
            RefOr::T(p) if p.parameter_in == ParameterIn::Query => Some(p.name.clone()),
            _ => None,
        })
        .collect()
}

/// A route layer: refuses a request naming a query parameter its route does not document.
pub async fn reject_unknown_params(
    State(known): State<Arc<KnownParams>>,
    request: Request,
    next: Next,
) -> Response {
    if let (Some(query), Some(route)) = (
        request.uri().query(),
        request.extensions().get::<MatchedPath>(),
    ) && let Some((name, takes)) = known.unknown(request.method(), route.as_str(), query)
    {
        return ApiError::UnknownParameter { name, takes }.into_response();
    }
    next.run(request).await
}
