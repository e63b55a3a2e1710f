"""Running your own study: a folder of recordings and judgments, judged in pairs and learned."""
